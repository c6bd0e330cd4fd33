// The deterministic speech timing model used until a TTS engine is plugged in: syllables (vowel
// groups) at a fixed rate, pauses at punctuation, and SML/SSML-style rate prosody (a rate of r
// makes its words last 1/r as long, as SSML 1.1 §3.2.4 `prosody rate` describes a relative rate).
#include <algorithm>
#include <cctype>
#include <cmath>

#include "scheduler/speech_timing.h"

namespace anima::scheduler {
namespace {

bool isVowel(char c) {
  c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u' || c == 'y';
}

}  // namespace

int TextSpeechModel::syllables(std::string_view word) {
  // Letters only, lower-cased on the fly; no allocation (this runs for every word of every block).
  char last = 0, second = 0, third = 0;  // the last three letters, most recent first
  int letters = 0, digits = 0, groups = 0;
  bool in_vowel = false;
  for (char raw : word) {
    unsigned char u = static_cast<unsigned char>(raw);
    if (std::isdigit(u)) {
      ++digits;
      continue;
    }
    if (!std::isalpha(u)) continue;
    char c = static_cast<char>(std::tolower(u));
    bool v = isVowel(c);
    if (v && !in_vowel) ++groups;
    in_vowel = v;
    third = second;
    second = last;
    last = c;
    ++letters;
  }
  if (letters == 0) return digits > 0 ? std::max(1, (digits * 3 + 1) / 2) : 0;
  // Silent final e ("come", "abode"), but not "-le" after a consonant ("humble").
  if (letters > 2 && last == 'e' && !isVowel(second) && !(second == 'l' && !isVowel(third))) --groups;
  return std::max(1, groups) + (digits * 3 + 1) / 2;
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
  std::vector<double> slots;  // per word: seconds from its start to the next word's, at the normal rate
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i >= text.size()) break;
    size_t b = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    std::string_view word = text.substr(b, i - b);
    int syl = syllables(word);
    double slot = syl * kSyllable_s + (syl > 0 ? kWordGap_s : 0.0);
    char last = word.back();
    if (last == ',' || last == ';' || last == ':') slot += kCommaPause_s;
    else if (last == '.' || last == '!' || last == '?') slot += kSentencePause_s;
    slots.push_back(slot);
  }
  const size_t words = slots.size();
  // Rate spans as steps of a running sum of log scales, so that nested spans multiply and the
  // cost stays linear in words + spans however many spans there are (rateOf() per word is not).
  std::vector<double> log_rate_step;
  for (const auto& span : prosody) {
    if (span.kind != "rate" || !std::isfinite(span.scale) || span.scale <= 0.0) continue;
    const size_t first = std::min<size_t>(span.first_word, words), end = std::min<size_t>(span.end_word, words);
    if (first >= end) continue;
    if (log_rate_step.empty()) log_rate_step.assign(words + 1, 0.0);
    log_rate_step[first] += std::log(span.scale);
    log_rate_step[end] -= std::log(span.scale);
  }
  std::vector<double> starts;
  starts.reserve(words + 1);
  double t = 0.0, log_rate = 0.0;
  for (size_t k = 0; k < words; ++k) {
    starts.push_back(t);
    if (log_rate_step.empty()) {
      t += slots[k];
    } else {
      log_rate += log_rate_step[k];
      t += slots[k] / std::exp(log_rate);
    }
  }
  starts.push_back(t);
  return starts;
}

SpeechTimes TextSpeechModel::time(const markup::Behavior& speech) const {
  SpeechTimes out;
  std::vector<double> starts = wordStarts(speech.text, speech.prosody);
  const size_t words = starts.size() - 1;
  const double natural = starts.back();
  // Explicit marker times are absolute anchors; text after the last one keeps its own length.
  double end = natural;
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
  return out;
}

}  // namespace anima::scheduler
