// Speech benchmark: Flite timing of a 20-word sentence, synthesized afresh every iteration (the
// cache of FliteSpeechTiming is cleared), with the default voice and with a clustergen voice.
#include <benchmark/benchmark.h>

#include "scheduler/speech_timing.h"
#include "speech/flite_speech_timing.h"

namespace {

anima::markup::Behavior twentyWords() {
  anima::markup::Behavior b;
  b.id = "s1";
  b.type = anima::markup::BehaviorType::Speech;
  b.text = "We will meet at the station before noon on Friday, and then we can talk about the whole plan together.";
  anima::markup::SpeechMarker m;
  m.id = "tm1";
  m.word_index = 10;
  b.markers.push_back(m);
  return b;
}

void timeSpeech(benchmark::State& state, const char* voice) {
  anima::speech::FliteSpeechTiming timing(*anima::speech::FliteVoice::open(voice));
  const anima::markup::Behavior b = twentyWords();
  anima::scheduler::SpeechTimes out;
  for (auto _ : state) {
    timing.clearCache();
    timing.time(b, out);
    // The const overload: the non-const one's "+m,r" constraint lets GCC 12 write a stale
    // register back into the variable.
    const double& duration = out.duration_s;
    benchmark::DoNotOptimize(duration);
  }
  state.counters["speech_s"] = out.duration_s;
}

void BM_SpeechTiming(benchmark::State& state) { timeSpeech(state, "kal16"); }
void BM_SpeechTimingSlt(benchmark::State& state) { timeSpeech(state, "slt"); }

}  // namespace

BENCHMARK(BM_SpeechTiming)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SpeechTimingSlt)->Unit(benchmark::kMillisecond);
