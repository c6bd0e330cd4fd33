// The live realizer (include/anima/anima.h): a block submitted while others run, until its start
// feedback; and one frame of a live stage.
#include <benchmark/benchmark.h>

#include <string>

#include "anima/anima.h"
#include "bench/typical_block.h"

namespace {

std::unique_ptr<anima::Realizer> liveStage(const std::string& tts) {
  anima::RealizerConfig config;
  config.tts = tts;
  config.characters = {"doctor"};
  return anima::Realizer::create(config);
}

// A running realizer: each iteration submits the typical block (a new id) 0.2 s after the last,
// so about a dozen blocks run at once, and stops the clock at the start feedback.
void submitToFirstFeedback(benchmark::State& state, const std::string& tts) {
  auto r = liveStage(tts);
  bool started = false;
  std::string want;
  r->onFeedback([&](const anima::Feedback& f) {
    if (f.xml.rfind("<blockProgress", 0) == 0 && f.xml.find(want) != std::string::npos) started = true;
  });
  int n = 0;
  double t = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    t += 0.2;
    r->advanceTo(t);
    const std::string block = anima::bench::typicalBlock(n);
    want = "\"bml" + std::to_string(n++) + ":start\"";
    started = false;
    state.ResumeTiming();
    r->submit(block, "bench.bml");
    if (!started) state.SkipWithError("no start feedback");
  }
}

void BM_SubmitToFirstFeedback(benchmark::State& s) { submitToFirstFeedback(s, "text"); }
void BM_SubmitToFirstFeedbackFlite(benchmark::State& s) { submitToFirstFeedback(s, "flite"); }

// One frame of a busy stage: a new typical block every 3 frames, so about 30 run at once (each
// lasts about 3 s), the motion re-compiled whenever one came.
void BM_LiveFrame(benchmark::State& state) {
  auto r = liveStage("text");
  int n = 0, frame = 0;
  for (auto _ : state) {
    if (frame % 3 == 0) {
      state.PauseTiming();
      r->submit(anima::bench::typicalBlock(n++), "bench.bml");
      state.ResumeTiming();
    }
    r->advanceTo(++frame / 30.0);
  }
}

}  // namespace

BENCHMARK(BM_LiveFrame)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SubmitToFirstFeedback)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SubmitToFirstFeedbackFlite)->Unit(benchmark::kMicrosecond);
