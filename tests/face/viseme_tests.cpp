// Letter-to-sound, phone -> viseme, text timing and coarticulation.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "face/coarticulation.h"
#include "face/letter_to_sound.h"
#include "face/visemes.h"

using namespace anima::face;

namespace {

std::string phonesOf(std::string_view word) {
  std::vector<std::string_view> p;
  wordToPhones(word, p);
  std::string s;
  for (auto x : p) {
    if (!s.empty()) s += ' ';
    s += x;
  }
  return s;
}

FaceWeights at(std::span<const VisemeKey> keys, double t, float* activity = nullptr) {
  FaceWeights w;
  VisemeJob job{keys, t, nullptr, &w, activity};
  REQUIRE(job.run());
  return w;
}

// Word starts for a sentence at `syllable_s` per syllable of each word.
std::vector<double> wordStarts(std::span<const int> syllables, double t0, double syllable_s, double& end_s) {
  std::vector<double> starts;
  double t = t0;
  for (int n : syllables) {
    starts.push_back(t);
    t += n * syllable_s;
  }
  end_s = t;
  return starts;
}

}  // namespace

TEST_SUITE("face") {

TEST_CASE("letterToSoundRulesPronounceRegularWords") {
  CHECK(phonesOf("cat") == "k ae t");
  CHECK(phonesOf("bed") == "b eh d");
  CHECK(phonesOf("ship") == "sh ih p");
  CHECK(phonesOf("phone") == "f ow n");
  CHECK(phonesOf("Speech") == "s p iy ch");
  CHECK(phonesOf("nation") == "n ey sh ax n");
}

TEST_CASE("theLexiconOverridesTheRulesForCommonWords") {
  CHECK(lexiconSize() >= 100);
  CHECK(phonesOf("the") == "dh ax");
  CHECK(phonesOf("one") == "w ah n");
  CHECK(phonesOf("said") == "s eh d");
  CHECK(phonesOf("Of") == "ah v");
  CHECK(phonesOf("42") == "f ao r t uw");
  CHECK(phonesOf("...").empty());
}

TEST_CASE("phonesMapOntoTheOculusVisemes") {
  CHECK(visemeOfPhone("p") == Viseme::PP);
  CHECK(visemeOfPhone("b") == Viseme::PP);
  CHECK(visemeOfPhone("m") == Viseme::PP);
  CHECK(visemeOfPhone("f") == Viseme::FF);
  CHECK(visemeOfPhone("dh") == Viseme::TH);
  CHECK(visemeOfPhone("t") == Viseme::DD);
  CHECK(visemeOfPhone("ng") == Viseme::kk);
  CHECK(visemeOfPhone("jh") == Viseme::CH);
  CHECK(visemeOfPhone("z") == Viseme::SS);
  CHECK(visemeOfPhone("l") == Viseme::nn);
  CHECK(visemeOfPhone("er") == Viseme::RR);
  CHECK(visemeOfPhone("AA1") == Viseme::aa);
  CHECK(visemeOfPhone("eh") == Viseme::E);
  CHECK(visemeOfPhone("iy") == Viseme::ih);
  CHECK(visemeOfPhone("ow") == Viseme::oh);
  CHECK(visemeOfPhone("uw") == Viseme::ou);
  CHECK(visemeOfPhone("pau") == Viseme::sil);
  CHECK_FALSE(visemeOfPhone("hh"));
  CHECK_FALSE(visemeOfPhone("xyz"));
}

TEST_CASE("timedPhonesSplitDiphthongsAndHhCopiesTheNextVowel") {
  const TimedPhone phones[] = {{0.0, 0.1, "hh"}, {0.1, 0.3, "ay"}, {0.3, 0.4, "pau"}, {0.4, 0.5, "qq"}};
  std::vector<VisemeKey> keys;
  visemesFromPhones(phones, keys);
  REQUIRE(keys.size() == 5);
  CHECK(keys[0].viseme == Viseme::aa);
  CHECK(keys[0].weight01 == doctest::Approx(0.5f));
  CHECK(keys[1].viseme == Viseme::aa);
  CHECK(keys[2].viseme == Viseme::ih);
  CHECK(keys[1].end_s == doctest::Approx(0.2));
  CHECK(keys[3].viseme == Viseme::sil);
  CHECK(keys[4].viseme == Viseme::sil);
  CHECK(validVisemeKeys(keys));
}

TEST_CASE("textVisemesFillEachWordSpanInOrder") {
  const double starts[] = {1.0, 1.4, 1.9};
  std::vector<VisemeKey> keys;
  visemesFromText("Hello, big world!", starts, 2.6, keys);
  REQUIRE(keys.size() > 8);
  CHECK(validVisemeKeys(keys));
  CHECK(keys.front().start_s == doctest::Approx(1.0));
  CHECK(keys.back().end_s == doctest::Approx(2.6));
  CHECK(keys.back().viseme == Viseme::sil);  // the "!" pause
  bool b_at_big = false;
  for (const VisemeKey& k : keys)
    if (k.start_s >= 1.4 && k.start_s < 1.45 && k.viseme == Viseme::PP) b_at_big = true;
  CHECK(b_at_big);
  // Fewer starts than words: the rest are spread to the end.
  std::vector<VisemeKey> spread;
  const double one[] = {0.0};
  visemesFromText("one two three four", one, 2.0, spread);
  CHECK(validVisemeKeys(spread));
  CHECK(spread.back().end_s == doctest::Approx(2.0));
}

TEST_CASE("bilabialsCloseTheLipsAtTheirCentre") {
  for (const char* text : {"papa", "mama", "baby"}) {
    CAPTURE(text);
    const double starts[] = {0.5};
    std::vector<VisemeKey> keys;
    visemesFromText(text, starts, 0.9, keys);
    int n_pp = 0;
    for (const VisemeKey& k : keys) {
      if (k.viseme != Viseme::PP) continue;
      ++n_pp;
      const FaceWeights w = at(keys, 0.5 * (k.start_s + k.end_s));
      CHECK(w[Arkit::mouthClose] > 0.6f);
      CHECK(w[Arkit::jawOpen] < 0.1f);
    }
    CHECK(n_pp == 2);
  }
  // And an open vowel between them opens the jaw clearly.
  const VisemeKey keys[] = {{0.0, 0.1, Viseme::PP}, {0.1, 0.25, Viseme::aa}, {0.25, 0.35, Viseme::PP}};
  CHECK(at(keys, 0.175)[Arkit::jawOpen] > 0.4f);
  CHECK(at(keys, 0.175)[Viseme::aa] > 0.6f);
}

TEST_CASE("theMouthIsClosedAQuarterSecondAfterSpeechEnds") {
  const double starts[] = {0.0, 0.3, 0.6};
  std::vector<VisemeKey> keys;
  visemesFromText("open wide ah", starts, 1.2, keys);
  CHECK(at(keys, 0.95)[Arkit::jawOpen] > 0.2f);  // still talking
  float activity = 1.0f;
  const FaceWeights w = at(keys, 1.2 + 0.25, &activity);
  for (float v : w.viseme) CHECK(v == 0.0f);
  CHECK(w[Arkit::jawOpen] == 0.0f);
  CHECK(w[Arkit::mouthFunnel] == 0.0f);
  CHECK(w[Arkit::mouthPucker] == 0.0f);
  CHECK(w[Arkit::mouthClose] == 0.0f);
  CHECK(activity == 0.0f);
  CHECK(at(keys, -0.25)[Arkit::jawOpen] == 0.0f);
}

// Local maxima of jawOpen sampled every 10 ms that rise at least 0.03 above the lowest value
// since the previous maximum.
static int jawOpenings(std::string_view text, std::span<const int> syllables, double syllable_s) {
  double end_s = 0.0;
  const std::vector<double> starts = wordStarts(syllables, 0.5, syllable_s, end_s);
  std::vector<VisemeKey> keys;
  visemesFromText(text, starts, end_s, keys);
  std::vector<float> jaw;
  for (double t = 0.0; t < end_s + 0.5; t += 0.01) jaw.push_back(at(keys, t)[Arkit::jawOpen]);
  int maxima = 0;
  float low = jaw[0];
  for (std::size_t i = 1; i + 1 < jaw.size(); ++i) {
    low = std::min(low, jaw[i]);
    if (jaw[i] > jaw[i - 1] && jaw[i] >= jaw[i + 1] && jaw[i] - low > 0.03f) {
      ++maxima;
      low = jaw[i];
    }
  }
  return maxima;
}

TEST_CASE("aTenWordSentenceOpensTheJawAboutOncePerSyllable") {
  // 10 words, 13 syllables, at 0.22 s per syllable (4.5 syllables/s, conversational).
  const int syllables[] = {1, 1, 1, 1, 1, 2, 2, 1, 1, 2};
  const int n = jawOpenings("We will meet at the station before noon on Friday.", syllables, 0.22);
  CHECK(n >= 10);
  CHECK(n <= 16);
  // 11 words, 12 syllables.
  const int syllables2[] = {1, 1, 1, 2, 1, 1, 2, 1, 1, 1, 1};
  const int n2 = jawOpenings("Please tell me about the best coffee shop in this town", syllables2, 0.22);
  CHECK(n2 >= 10);
  CHECK(n2 <= 14);
}

TEST_CASE("visemeWeightsAreContinuousBetweenFrames") {
  const int syllables[] = {1, 2, 1, 3, 1};
  double end_s = 0.0;
  const std::vector<double> starts = wordStarts(syllables, 0.2, 0.18, end_s);
  std::vector<VisemeKey> keys;
  visemesFromText("My baby sees fabulous fish", starts, end_s, keys);
  const double frame = 1.0 / 30.0;
  float worst = 0.0f;
  for (double t = 0.0; t < end_s + 0.4; t += 0.002) {
    const FaceWeights a = at(keys, t), b = at(keys, t + frame);
    for (std::size_t c = 0; c < kArkitCount; ++c) worst = std::max(worst, std::fabs(a.arkit[c] - b.arkit[c]));
    for (std::size_t v = 0; v < kVisemeCount; ++v) worst = std::max(worst, std::fabs(a.viseme[v] - b.viseme[v]));
  }
  CHECK(worst <= 0.35f);
}

TEST_CASE("theCursorGivesTheSameWeightsForwardAndBackward") {
  const double starts[] = {0.0, 0.4, 0.9};
  std::vector<VisemeKey> keys;
  visemesFromText("quick brown fox", starts, 1.3, keys);
  std::size_t cursor = 0;
  auto check = [&](double t) {
    FaceWeights with, without;
    REQUIRE(VisemeJob{keys, t, &cursor, &with, nullptr}.run());
    REQUIRE(VisemeJob{keys, t, nullptr, &without, nullptr}.run());
    CHECK(with.viseme == without.viseme);
    CHECK(with.arkit == without.arkit);
  };
  for (double t = -0.3; t < 1.8; t += 1.0 / 30.0) check(t);
  CHECK(cursor > 0);
  for (double t = 1.8; t > -0.3; t -= 0.05) check(t);
  CHECK(cursor == 0);
}

TEST_CASE("visemeJobValidateRejectsEachBadInput") {
  const VisemeKey keys[] = {{0.0, 0.1, Viseme::aa}};
  FaceWeights w;
  std::size_t cursor = 2;
  CHECK(VisemeJob{keys, 0.0, nullptr, &w, nullptr}.validate());
  CHECK_FALSE(VisemeJob{keys, 0.0, nullptr, nullptr, nullptr}.validate());
  CHECK_FALSE(VisemeJob{keys, std::nan(""), nullptr, &w, nullptr}.validate());
  CHECK_FALSE(VisemeJob{keys, 0.0, &cursor, &w, nullptr}.validate());
  CHECK_FALSE(VisemeJob{keys, 0.0, &cursor, &w, nullptr}.run());
  const VisemeKey backwards[] = {{0.2, 0.3, Viseme::aa}, {0.0, 0.1, Viseme::E}};
  CHECK_FALSE(validVisemeKeys(backwards));
  const VisemeKey inverted[] = {{0.2, 0.1, Viseme::aa}};
  CHECK_FALSE(validVisemeKeys(inverted));
}

}  // TEST_SUITE
