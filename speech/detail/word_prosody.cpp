#include "speech/detail/word_prosody.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

namespace anima::speech::detail {
namespace {

// A break span's value: seconds as the markup readers write them ("0.5"); nullopt otherwise.
std::optional<double> breakSeconds(const std::string& v) {
  if (v.empty()) return std::nullopt;
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (end != v.c_str() + v.size() || !std::isfinite(x) || x < 0.0 || x > 60.0) return std::nullopt;
  return x;
}

// A pitch span's factor: its scale, or for hertz ("120Hz", "+10Hz": SSML) the factor that
// takes the voice's mean F0 there.
double pitchScale(const markup::ProsodySpan& s, double base_f0_hz) {
  if (!s.value.ends_with("Hz") || !(base_f0_hz > 0.0)) return s.scale;
  const std::string number = s.value.substr(0, s.value.size() - 2);
  char* end = nullptr;
  const double hz = std::strtod(number.c_str(), &end);
  if (end != number.c_str() + number.size() || !std::isfinite(hz)) return 1.0;
  const bool relative = s.value.front() == '+' || s.value.front() == '-';
  return (relative ? base_f0_hz + hz : hz) / base_f0_hz;
}

double validScale(double s) { return std::isfinite(s) && s > 0.0 ? s : 1.0; }

}  // namespace

std::vector<std::string_view> splitWords(std::string_view text) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    const size_t b = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i > b) words.push_back(text.substr(b, i - b));
  }
  return words;
}

std::vector<WordProsody> wordProsody(size_t words, std::span<const markup::ProsodySpan> spans, double base_f0_hz) {
  std::vector<WordProsody> out(words + 1);
  for (const markup::ProsodySpan& s : spans) {
    const size_t first = std::min<size_t>(s.first_word, words), end = std::min<size_t>(s.end_word, words);
    if (s.kind == "break") {
      if (const std::optional<double> gap = breakSeconds(s.value)) out[first].break_before_s += *gap;
      continue;
    }
    for (size_t w = first; w < end; ++w) {
      WordProsody& p = out[w];
      if (s.kind == "rate") {
        p.rate *= std::clamp(validScale(s.scale), 0.1, 10.0);
      } else if (s.kind == "pitch") {
        p.pitch *= std::clamp(validScale(pitchScale(s, base_f0_hz)), 0.25, 4.0);
      } else if (s.kind == "volume") {
        p.gain *= std::clamp(validScale(s.scale), 0.0, 4.0);
      } else if (s.kind == "emphasis") {
        if (s.value == "strong") {
          p.stretch *= 1.2;
          p.gain *= 1.4;
        } else if (s.value == "moderate" || s.value.empty()) {
          p.stretch *= 1.1;
          p.gain *= 1.2;
        } else if (s.value == "reduced") {
          p.stretch *= 0.95;
          p.gain *= 0.8;
        }
      }
    }
  }
  return out;
}

}  // namespace anima::speech::detail
