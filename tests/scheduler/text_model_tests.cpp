// The deterministic text speech model with prosody: rate spans stretch their words by 1/rate
// (vhml/EXPECTATIONS.md 09: "At -20 % rate, "Slowly now." lasts longer"); the other prosody
// kinds leave timing alone.
#include <doctest/doctest.h>

#include <cctype>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "scheduler/speech_timing.h"

using namespace anima;
using scheduler::TextSpeechModel;

namespace {

markup::ProsodySpan span(uint32_t first, uint32_t end, const char* kind, double scale, const char* value = "") {
  markup::ProsodySpan p;
  p.first_word = first;
  p.end_word = end;
  p.kind = kind;
  p.value = value;
  p.scale = scale;
  return p;
}

markup::Behavior speech(const char* text, std::vector<markup::ProsodySpan> prosody = {}) {
  markup::Behavior b;
  b.id = "s1";
  b.type = markup::BehaviorType::Speech;
  b.text = text;
  b.prosody = std::move(prosody);
  return b;
}

markup::SpeechMarker marker(const char* id, uint32_t word_index) {
  markup::SpeechMarker m;
  m.id = id;
  m.word_index = word_index;
  return m;
}

// Length of words [first, end) of a plain text: start of word `end` minus start of `first`.
double slot(const std::vector<double>& starts, size_t first, size_t end) { return starts[end] - starts[first]; }

constexpr const char* kText = "Slowly now. Higher and wider. Louder!";

}  // namespace

TEST_SUITE("scheduler") {

TEST_CASE("textModelRateSpanStretchesItsWordsByTheInverseRate") {
  const auto plain = TextSpeechModel::wordStarts(kText);
  REQUIRE(plain.size() == 7);  // six words and the end
  const std::vector<markup::ProsodySpan> rate = {span(0, 2, "rate", 0.8, "-20%")};
  const auto slow = TextSpeechModel::wordStarts(kText, rate);
  REQUIRE(slow.size() == plain.size());
  // "Slowly now." (words 0-1, with the sentence pause after "now.") lasts 1/0.8 as long.
  CHECK(slot(slow, 0, 2) == doctest::Approx(slot(plain, 0, 2) / 0.8));
  // The words after the span keep their own lengths; only their start moves.
  for (size_t k = 2; k + 1 < plain.size(); ++k) CHECK(slot(slow, k, k + 1) == doctest::Approx(slot(plain, k, k + 1)));
  CHECK(slow.back() == doctest::Approx(plain.back() + slot(plain, 0, 2) * (1.0 / 0.8 - 1.0)));
  CHECK(slow.back() > plain.back());
}

TEST_CASE("textModelFasterRateShortensAndNestedRatesMultiply") {
  const auto plain = TextSpeechModel::wordStarts(kText);
  const std::vector<markup::ProsodySpan> fast = {span(2, 5, "rate", 1.25, "fast")};
  const auto f = TextSpeechModel::wordStarts(kText, fast);
  CHECK(slot(f, 2, 5) == doctest::Approx(slot(plain, 2, 5) / 1.25));
  CHECK(slot(f, 0, 2) == doctest::Approx(slot(plain, 0, 2)));
  CHECK(f.back() < plain.back());

  // <rate speed="-50%"> around all, <rate speed="+100%"> around "Higher": 0.5 * 2 = 1 there.
  const std::vector<markup::ProsodySpan> nested = {span(0, 6, "rate", 0.5), span(2, 3, "rate", 2.0)};
  const auto n = TextSpeechModel::wordStarts(kText, nested);
  CHECK(slot(n, 2, 3) == doctest::Approx(slot(plain, 2, 3)));
  CHECK(slot(n, 0, 2) == doctest::Approx(slot(plain, 0, 2) * 2.0));
  CHECK(TextSpeechModel::rateOf(2, nested) == doctest::Approx(1.0));
  CHECK(TextSpeechModel::rateOf(3, nested) == doctest::Approx(0.5));
  CHECK(TextSpeechModel::rateOf(6, nested) == doctest::Approx(1.0));  // past every span
}

TEST_CASE("textModelIgnoresNonRateProsodyAndUnusableScales") {
  const auto plain = TextSpeechModel::wordStarts(kText);
  // vhml/EXPECTATIONS.md: pitch, range, volume, emphasis and say-as give no timing change.
  const std::vector<markup::ProsodySpan> others = {
      span(2, 5, "pitch", 1.1, "+10%"), span(2, 5, "range", 1.2, "+20%"), span(5, 6, "volume", 1.5, "loud"),
      span(0, 1, "emphasis", 1.0, "strong"), span(0, 6, "say-as", 1.0, "date")};
  const auto o = TextSpeechModel::wordStarts(kText, others);
  for (size_t k = 0; k < plain.size(); ++k) CHECK(o[k] == doctest::Approx(plain[k]));
  // A rate scale that is zero, negative or not finite counts as 1 (no division by zero).
  const std::vector<markup::ProsodySpan> bad = {span(0, 2, "rate", 0.0), span(2, 4, "rate", -1.0),
                                                span(4, 6, "rate", std::numeric_limits<double>::quiet_NaN())};
  const auto b = TextSpeechModel::wordStarts(kText, bad);
  for (size_t k = 0; k < plain.size(); ++k) CHECK(b[k] == doctest::Approx(plain[k]));
  // A span past the text's last word changes nothing.
  const std::vector<markup::ProsodySpan> beyond = {span(10, 20, "rate", 0.5)};
  CHECK(TextSpeechModel::wordStarts(kText, beyond).back() == doctest::Approx(plain.back()));
}

TEST_CASE("textModelTimeAppliesRateToDurationAndMarkers") {
  const TextSpeechModel model;
  markup::Behavior plain = speech(kText);
  plain.markers = {marker("m_higher", 2), marker("m_end", 6)};
  markup::Behavior slow = speech(kText, {span(0, 2, "rate", 0.8, "-20%")});
  slow.markers = plain.markers;
  const scheduler::SpeechTimes p = model.time(plain);
  const scheduler::SpeechTimes s = model.time(slow);
  REQUIRE(p.marker_s.size() == 2);
  REQUIRE(s.marker_s.size() == 2);
  CHECK(s.marker_s[0] == doctest::Approx(p.marker_s[0] / 0.8));  // "Higher" starts after the slowed words
  CHECK(s.marker_s[1] == doctest::Approx(s.duration_s));          // a marker after the last word is the end
  CHECK(s.duration_s - s.marker_s[0] == doctest::Approx(p.duration_s - p.marker_s[0]));
  CHECK(s.duration_s > p.duration_s);
}

TEST_CASE("textModelExplicitMarkerTimesStayAnchorsUnderRate") {
  const TextSpeechModel model;
  markup::Behavior b = speech("one two three four", {span(0, 4, "rate", 0.5)});
  markup::SpeechMarker m = marker("tm1", 2);
  m.time_s = 1.0;  // `<tm time="1.0">` before "three"
  b.markers = {m};
  const scheduler::SpeechTimes t = model.time(b);
  REQUIRE(t.marker_s.size() == 1);
  CHECK(t.marker_s[0] == doctest::Approx(1.0));
  const auto starts = TextSpeechModel::wordStarts(b.text, b.prosody);
  // The slowed text after the anchor keeps its (slowed) length.
  CHECK(t.duration_s == doctest::Approx(std::max(starts.back(), 1.0 + (starts.back() - starts[2]))));
}

TEST_CASE("textModelManyOverlappingRateSpansAgreeWithRateOf") {
  std::string text;
  for (int k = 0; k < 200; ++k) text += (k % 7 == 6) ? "word. " : "syllable ";
  std::vector<markup::ProsodySpan> spans;
  for (uint32_t k = 0; k < 300; ++k)  // nested and overlapping, some past the end
    spans.push_back(span(k % 190, k % 190 + 1 + (k * 37) % 40, "rate", 0.6 + 0.1 * static_cast<double>(k % 9)));
  const auto plain = TextSpeechModel::wordStarts(text);
  const auto rated = TextSpeechModel::wordStarts(text, spans);
  REQUIRE(rated.size() == plain.size());
  for (size_t k = 0; k + 1 < plain.size(); ++k) {
    CAPTURE(k);
    const double rate = TextSpeechModel::rateOf(static_cast<uint32_t>(k), spans);
    CHECK(rated[k + 1] - rated[k] == doctest::Approx((plain[k + 1] - plain[k]) / rate));
  }
  // One span per word over a long text: linear in words + spans.
  std::string big;
  std::vector<markup::ProsodySpan> per_word;
  for (uint32_t k = 0; k < 100000; ++k) {
    big += "go ";
    per_word.push_back(span(k, k + 1, "rate", 0.5));
  }
  const auto slow = TextSpeechModel::wordStarts(big, per_word);
  CHECK(slow.back() == doctest::Approx(TextSpeechModel::wordStarts(big).back() * 2.0));
}

TEST_CASE("textModelWordStartsAgreeWithSyllablesWordByWord") {
  // wordStarts() reads 64 characters at a time; syllables() one word a character at a time.
  // On random texts of every character class (spaces of all kinds, letters of both cases,
  // digits, apostrophes, hyphens, punctuation, bytes past ASCII), with words of up to 150
  // characters that cross the 64-character windows anywhere, both must give the same times.
  std::mt19937 rng(1212);
  const std::string alphabet = "aeiouyAEIOUYbcdlmnrstBCDLMNRST0123456789'-.,;:!?()\xc3\xa9 \t\n\r\v\f";
  for (int n = 0; n < 3000; ++n) {
    std::string text;
    const int words = static_cast<int>(rng() % 30);
    for (int w = 0; w < words; ++w) {
      const int len = rng() % 10 == 0 ? 40 + static_cast<int>(rng() % 110) : 1 + static_cast<int>(rng() % 12);
      // Half the words are letters only, maybe with punctuation before or after: one run of
      // letters. The others mix every class.
      const bool plain = rng() % 2 == 0;
      if (plain && rng() % 5 == 0) text += '(';
      for (int c = 0; c < len; ++c) text += alphabet[rng() % (plain ? 24 : alphabet.size())];
      if (plain && rng() % 3 == 0) text += ".,;:!?"[rng() % 6];
      text += rng() % 4 == 0 ? "\t " : " ";
    }
    // The oracle: words split at spaces, each timed from syllables() and its last character.
    std::vector<double> expected{0.0};
    size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      if (i >= text.size()) break;
      const size_t first = i;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      const int syl = TextSpeechModel::syllables(std::string_view(text).substr(first, i - first));
      double slot = syl * TextSpeechModel::kSyllable_s + (syl > 0 ? TextSpeechModel::kWordGap_s : 0.0);
      const char last = text[i - 1];
      if (last == ',' || last == ';' || last == ':') slot += TextSpeechModel::kCommaPause_s;
      else if (last == '.' || last == '!' || last == '?') slot += TextSpeechModel::kSentencePause_s;
      expected.push_back(expected.back() + slot);
    }
    const auto starts = TextSpeechModel::wordStarts(text);
    CAPTURE(text);
    REQUIRE(starts.size() == expected.size());
    for (size_t k = 0; k < starts.size(); ++k) CHECK(starts[k] == expected[k]);
  }
}

}  // TEST_SUITE
