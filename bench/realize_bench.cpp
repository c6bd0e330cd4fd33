// Realizer benchmarks: one whole realizer frame for N characters (BM_Frame: programs -> channel
// targets -> normalized pose with gaze and the motion filter -> face weights -> morph weights ->
// local joint transforms; no skinning), and a 60 s document realized and written as GLB and
// timeline in memory (BM_Realize60s). BM_Frame's reference is BM_Pose67x1000 (body_bench.cpp),
// whose per-character time the same run reports. Figures: docs/BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include "audio/mixer.h"
#include "audio/wav.h"
#include "speech/flite_speech_timing.h"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "body/transform.h"
#include "character/default_character.h"
#include "character/gltf_writer.h"
#include "character/rig.h"
#include "markup/diagnostics.h"
#include "realizer/behaviors/compile.h"
#include "realizer/behaviors/gesture_lexicon.h"
#include "realizer/frame/character_frame.h"
#include "realizer/outputs/timeline.h"
#include "realizer/realize.h"
#include "realizer/session.h"

namespace {

using namespace anima;

constexpr double kFps = 30.0;
constexpr int kSegments = 15;     // 4 s each: a 60 s document
constexpr double kSegment_s = 4.0;

// One BML block of kSegments segments, each: a sentence with its visemes, a beat on a word of it,
// a WAIST gaze to the left and back, a nod, raised brows. Idle runs under all of it.
std::string document() {
  std::string body;
  for (int k = 0; k < kSegments; ++k) {
    const std::string n = std::to_string(k);
    auto at = [&](double offset_s) { return std::to_string(k * kSegment_s + offset_s); };
    body += "<speech id=\"s" + n + "\" start=\"" + at(0.0) +
            "\"><text>We will meet at the <sync id=\"t1\"/>station before noon on Friday.</text></speech>";
    body += "<gesture id=\"g" + n + "\" lexeme=\"BEAT\" mode=\"RIGHT_HAND\" stroke=\"s" + n + ":t1\"/>";
    body += "<gaze id=\"z" + n + "\" target=\"left\" influence=\"WAIST\" start=\"" + at(0.3) + "\" ready=\"" + at(1.0) +
            "\" relax=\"" + at(2.5) + "\" end=\"" + at(3.0) + "\"/>";
    body += "<head id=\"h" + n + "\" lexeme=\"NOD\" start=\"" + at(1.6) + "\"/>";
    body += "<faceLexeme id=\"f" + n + "\" lexeme=\"RAISE_BROWS\" amount=\"0.7\" start=\"" + at(0.2) + "\" attackPeak=\"" +
            at(0.5) + "\" relax=\"" + at(2.5) + "\" end=\"" + at(3.0) + "\"/>";
  }
  return "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml1\" characterId=\"anima\">" + body + "</bml>";
}

// The document planned and compiled once, and the character plan realize() would build from it.
struct Compiled {
  realizer::Session session;
  realizer::CompiledRun run;
  realizer::CharacterPlan plan;
  double duration_s = 0.0;
  bool ok = false;
  Compiled() {
    session.submit(document(), "bench.bml", ".", 0.0);
    markup::Diagnostics diagnostics;
    run = realizer::compileRun(session.plans(), {}, diagnostics);
    // As realize() does: until every plan has ended, then half a second to settle.
    duration_s = run.end_s;
    for (const auto& p : session.plans())
      if (scheduler::started(p)) duration_s = std::max(duration_s, p.end_s);
    duration_s += 0.5;
    plan = realizer::planCharacter(run, 0, duration_s, true, 1);
    ok = !session.hasErrors() && run.realized == 5 * kSegments;
  }
};

const Compiled& compiled() {
  static const Compiled c;
  return c;
}

struct Character {
  realizer::CharacterFrame frame;
  std::vector<body::Transform> local;
  double t_s = 0.0;
  Character(uint64_t seed, double t0_s)
      : frame(character::defaultCharacter(), realizer::GestureLexicon::builtIn(), {kFps, true, seed, true}),
        local(frame.rig().skeleton.rest_local.size()), t_s(t0_s) {}
  // Back to the start of the plan, then up to t_s frame by frame (frames ask for increasing time).
  void restart(const realizer::CharacterPlan& plan, double t0_s) {
    frame.setPlan(plan.programs, plan.face);
    for (t_s = 0.0; t_s < t0_s; t_s += 1.0 / kFps) frame.frame(t_s);
  }
};

void BM_Frame(benchmark::State& state) {
  const Compiled& c = compiled();
  if (!c.ok) {
    state.SkipWithError("the benchmark document did not compile into 75 programs");
    return;
  }
  const auto n = static_cast<size_t>(state.range(0));
  // Characters spread over the document, each with its own idle seed. (A CharacterFrame's body
  // refers to its rig, so characters stay where they were built.)
  std::vector<std::unique_ptr<Character>> characters;
  for (size_t i = 0; i < n; ++i) {
    characters.push_back(std::make_unique<Character>(i + 1, 0.0));
    characters.back()->restart(c.plan, c.duration_s * static_cast<double>(i) / static_cast<double>(n));
  }
  for (auto _ : state) {
    for (const auto& p : characters) {
      Character& ch = *p;
      if (ch.t_s > c.duration_s) {
        state.PauseTiming();
        ch.restart(c.plan, 0.0);
        state.ResumeTiming();
      }
      ch.frame.frame(ch.t_s);
      character::toLocal(ch.frame.rig(), ch.frame.pose(), ch.local);
      benchmark::DoNotOptimize(ch.local.data());
      benchmark::DoNotOptimize(ch.frame.morphWeights().data());
      ch.t_s += 1.0 / kFps;
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["us_per_character"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(n) / 1e6,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Frame)->Arg(1)->Arg(100)->Unit(benchmark::kMicrosecond);

// `anima realize` without the file system, voice included: the document's bytes in; Flite's
// synthesis and timing, planning, realization, GLB bytes, timeline JSON and the mixed WAV out.
void BM_Realize60s(benchmark::State& state) {
  const Compiled& c = compiled();
  if (!c.ok) {
    state.SkipWithError("the benchmark document did not compile into 75 programs");
    return;
  }
  const character::Character& ch = character::defaultCharacter();
  const std::string doc = document();
  double duration_s = 0.0;
  size_t bytes = 0;
  for (auto _ : state) {
    auto tts = std::make_shared<speech::FliteSpeechTiming>();  // a new voice: nothing cached
    realizer::SessionOptions so;
    so.speech = tts;
    realizer::Session session(so);
    session.submit(doc, "bench.bml", ".", 0.0);
    const realizer::SessionResult planned = session.finish();
    realizer::RealizeOptions options;
    options.fps = kFps;
    options.tts = tts.get();
    markup::Diagnostics diagnostics;
    const realizer::Realized r = realizer::realize(planned.plans, ch, options, diagnostics);
    auto glb = character::writeGlb(ch, &r.animation);
    if (!glb || r.audio.empty()) {
      state.SkipWithError("writeGlb failed or nothing was said");
      return;
    }
    const std::string timeline = realizer::timelineJson(r, ch, planned.feedback);
    std::vector<audio::MixInput> inputs;
    for (const auto& clip : r.audio) inputs.push_back({clip.audio->samples, clip.audio->sample_rate_hz, clip.start_s, 1.0f});
    audio::MixOptions mo;
    mo.sample_rate_hz = 22050;
    mo.min_duration_s = r.duration_s;
    const std::vector<unsigned char> wav = audio::encodeWav16(audio::mixSpeeches(inputs, mo).audio);
    duration_s = r.duration_s;
    bytes = glb.value().size() + timeline.size() + wav.size();
    benchmark::DoNotOptimize(glb.value().data());
    benchmark::DoNotOptimize(timeline.data());
    benchmark::DoNotOptimize(wav.data());
  }
  state.counters["realized_s"] = duration_s;
  state.counters["output_MB"] = static_cast<double>(bytes) / 1e6;
  // Seconds of animation per second of wall clock.
  state.counters["x_real_time"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * duration_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Realize60s)->Unit(benchmark::kMillisecond);

}  // namespace
