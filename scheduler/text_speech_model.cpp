// The deterministic speech timing model used until a TTS engine is plugged in: syllables (vowel
// groups) at a fixed rate, pauses at punctuation, and SML/SSML-style rate prosody (a rate of r
// makes its words last 1/r as long, as SSML 1.1 §3.2.4 `prosody rate` describes a relative rate).
#include <algorithm>
#include <array>
#include <cmath>

#include "scheduler/speech_timing.h"

namespace anima::scheduler {
namespace {

// Character classes as the "C" locale has them, from one table lookup per character (this
// runs for every character of every speech).
enum CharClass : uint8_t { kSpace = 1, kDigit = 2, kLetter = 4, kVowel = 8 };
constexpr std::array<uint8_t, 256> kClasses = [] {
  std::array<uint8_t, 256> t{};
  for (unsigned char c : {' ', '\t', '\n', '\v', '\f', '\r'}) t[c] = kSpace;
  for (int c = '0'; c <= '9'; ++c) t[static_cast<size_t>(c)] = kDigit;
  for (int c = 'a'; c <= 'z'; ++c) t[static_cast<size_t>(c)] = t[static_cast<size_t>(c - 32)] = kLetter;
  for (unsigned char c : {'a', 'e', 'i', 'o', 'u', 'y'}) t[c] = t[c - 32] = kLetter | kVowel;
  return t;
}();
bool isSpace(unsigned char c) { return (kClasses[c] & kSpace) != 0; }
// Only for the letters kept by SyllableCounter (0 = none yet).
bool isVowel(char c) { return (kClasses[static_cast<unsigned char>(c)] & kVowel) != 0; }

}  // namespace

// Syllables of one word fed a character at a time: letters only, lower-cased on the fly, no
// allocation. wordStarts() feeds it while it splits the text, so a speech is read once.
class SyllableCounter {
 public:
  void feed(unsigned char u) { feed(u, kClasses[u]); }
  void feed(unsigned char u, uint8_t cls) {
    if (cls & kDigit) {
      ++digits_;
      return;
    }
    if (!(cls & kLetter)) return;
    char c = static_cast<char>(u | 0x20);
    bool v = (cls & kVowel) != 0;
    if (v && !in_vowel_) ++groups_;
    in_vowel_ = v;
    third_ = second_;
    second_ = last_;
    last_ = c;
    ++letters_;
  }
  int count() const {
    if (letters_ == 0) return digits_ > 0 ? std::max(1, (digits_ * 3 + 1) / 2) : 0;
    int groups = groups_;
    // Silent final e ("come", "abode"), but not "-le" after a consonant ("humble").
    if (letters_ > 2 && last_ == 'e' && !isVowel(second_) && !(second_ == 'l' && !isVowel(third_))) --groups;
    return std::max(1, groups) + (digits_ * 3 + 1) / 2;
  }

 private:
  char last_ = 0, second_ = 0, third_ = 0;  // the last three letters, most recent first
  int letters_ = 0, digits_ = 0, groups_ = 0;
  bool in_vowel_ = false;
};

int TextSpeechModel::syllables(std::string_view word) {
  SyllableCounter counter;
  for (char c : word) counter.feed(static_cast<unsigned char>(c));
  return counter.count();
}

double TextSpeechModel::rateOf(uint32_t word, std::span<const markup::ProsodySpan> prosody) {
  double rate = 1.0;
  for (const auto& span : prosody) {
    if (span.kind != "rate" || word < span.first_word || word >= span.end_word) continue;
    if (std::isfinite(span.scale) && span.scale > 0.0) rate *= span.scale;
  }
  return rate;
}

std::vector<double> TextSpeechModel::wordStarts(std::string_view text) { return wordStarts(text, {}); }

std::vector<double> TextSpeechModel::wordStarts(std::string_view text, std::span<const markup::ProsodySpan> prosody) {
  std::vector<double> slots, starts;
  wordStarts(text, prosody, slots, starts);
  return starts;
}

void TextSpeechModel::wordStarts(std::string_view text, std::span<const markup::ProsodySpan> prosody,
                                 std::vector<double>& slots, std::vector<double>& starts) {
  auto isRate = [](const markup::ProsodySpan& span) {
    return span.kind == "rate" && std::isfinite(span.scale) && span.scale > 0.0;
  };
  const bool rated = std::any_of(prosody.begin(), prosody.end(), isRate);
  // Per word, seconds from its start to the next word's at the normal rate: summed straight
  // into starts, and kept (slots) only when rate spans will rescale them.
  slots.clear();
  starts.clear();
  double t = 0.0;
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  size_t i = 0;
  while (i < n) {
    while (i < n && isSpace(p[i])) ++i;
    if (i >= n) break;
    SyllableCounter counter;
    for (; i < n; ++i) {
      const uint8_t cls = kClasses[p[i]];
      if (cls & kSpace) break;
      counter.feed(p[i], cls);
    }
    int syl = counter.count();
    double slot = syl * kSyllable_s + (syl > 0 ? kWordGap_s : 0.0);
    const unsigned char last = p[i - 1];
    if (last == ',' || last == ';' || last == ':') slot += kCommaPause_s;
    else if (last == '.' || last == '!' || last == '?') slot += kSentencePause_s;
    starts.push_back(t);
    t += slot;
    if (rated) slots.push_back(slot);
  }
  starts.push_back(t);
  if (!rated) return;
  const size_t words = slots.size();
  // Rate spans as steps of a running sum of log scales, so that nested spans multiply and the
  // cost stays linear in words + spans however many spans there are (rateOf() per word is not).
  std::vector<double> log_rate_step;
  for (const auto& span : prosody) {
    if (!isRate(span)) continue;
    const size_t first = std::min<size_t>(span.first_word, words), end = std::min<size_t>(span.end_word, words);
    if (first >= end) continue;
    if (log_rate_step.empty()) log_rate_step.assign(words + 1, 0.0);
    log_rate_step[first] += std::log(span.scale);
    log_rate_step[end] -= std::log(span.scale);
  }
  if (log_rate_step.empty()) return;  // no rate span covers a word: the starts stand
  t = 0.0;
  double log_rate = 0.0;
  for (size_t k = 0; k < words; ++k) {
    starts[k] = t;
    log_rate += log_rate_step[k];
    t += slots[k] / std::exp(log_rate);
  }
  starts[words] = t;
}

void TextSpeechModel::time(const markup::Behavior& speech, SpeechTimes& out) const {
  // Scratch per thread: the model is shared, and timing a speech must not allocate.
  thread_local std::vector<double> slots, starts;
  wordStarts(speech.text, speech.prosody, slots, starts);
  const size_t words = starts.size() - 1;
  const double natural = starts.back();
  // Explicit marker times are absolute anchors; text after the last one keeps its own length.
  double end = natural;
  out.marker_s.clear();
  out.marker_s.reserve(speech.markers.size());
  for (const auto& m : speech.markers) {
    size_t k = std::min<size_t>(m.word_index, words);
    if (std::isfinite(m.time_s)) {
      out.marker_s.push_back(m.time_s);
      end = std::max(end, m.time_s + (natural - starts[k]));
    } else {
      out.marker_s.push_back(starts[k]);
    }
  }
  out.duration_s = end;
}

}  // namespace anima::scheduler
