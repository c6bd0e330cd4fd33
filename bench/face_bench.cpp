// Face benchmark: the face part of one frame (three face programs' envelopes and AUs, viseme
// coarticulation, blink, eyelid-pitch coupling -> FaceWeights) for N characters per iteration.
// Each character has its own speech, blinks, programs and viseme cursor; time advances 1/30 s per
// iteration and wraps over a 12 s loop, so the cursors walk forward as they do in a realizer.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

#include "face/blinks.h"
#include "face/face_frame.h"
#include "face/visemes.h"

namespace {

using namespace anima::face;

constexpr double kLoop_s = 12.0;

struct Character {
  std::vector<FaceProgram> programs;
  std::vector<VisemeKey> visemes;
  std::vector<double> blinks;
  std::size_t cursor = 0;
  FaceWeights out;
};

Character makeCharacter(int i) {
  Character c;
  const double offset = 0.1 * (i % 7);
  const char* lexemes[] = {"JOY", "RAISE_BROWS", "THINKING"};
  for (int k = 0; k < 3; ++k) {
    const double s = offset + 3.0 * k;
    FaceProgram p;
    makeFaceProgram(*findExpression(lexemes[k]), {s, s + 0.3, s + 4.0, s + 4.6}, 0.7f, false,
                    static_cast<std::uint16_t>(k), p);
    c.programs.push_back(p);
  }
  const std::string text = "We will meet at the station before noon on Friday, and then we can talk about the plan.";
  std::vector<double> starts;
  for (int w = 0; w < 18; ++w) starts.push_back(0.5 + offset + 0.32 * w);
  visemesFromText(text, starts, 0.5 + offset + 0.32 * 18, c.visemes);
  planBlinks(kLoop_s, static_cast<std::uint64_t>(i) + 1, {}, c.blinks);
  return c;
}

void BM_Face(benchmark::State& state) {
  std::vector<Character> characters;
  for (int i = 0; i < state.range(0); ++i) characters.push_back(makeCharacter(i));
  double t = 0.0;
  for (auto _ : state) {
    for (Character& c : characters) {
      if (t == 0.0) c.cursor = 0;
      const FaceFrameJob job{c.programs, c.visemes, &c.cursor, c.blinks, t, 0.1f, &c.out};
      job.run();
      benchmark::DoNotOptimize(c.out);
    }
    t += 1.0 / 30.0;
    if (t >= kLoop_s) t = 0.0;
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Face)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace
