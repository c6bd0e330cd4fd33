#include "markup/detail/text.h"

#include <charconv>
#include <cmath>
#include <cstdint>

namespace anima::markup::detail {

std::optional<double> parseNumber(std::string_view text) {
  // A digit, or a digit, a dot and a digit (start="0", amount="0.4", the offset of "s1:tm3+0.2"),
  // read at once as the loop below reads them.
  if (const size_t n = text.size(); n == 1 || n == 3) {
    const auto digit = [](char c) { return static_cast<unsigned>(c - '0') <= 9; };
    if (n == 1 && digit(text[0])) return static_cast<double>(text[0] - '0');
    if (n == 3 && digit(text[0]) && text[1] == '.' && digit(text[2]))
      return static_cast<double>((text[0] - '0') * 10 + (text[2] - '0')) / 1e1;
  }
  size_t b = 0, e = text.size();
  while (b < e && isXmlSpace(text[b])) ++b;
  while (e > b && isXmlSpace(text[e - 1])) --e;
  if (b == e) return std::nullopt;
  std::string_view s = text.substr(b, e - b);
  if (s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  // [-]digits[.digits] with at most 15 digits (nearly every number in markup): the digits are
  // an exact integer below 2^53 and the power of ten is exact, so one division rounds
  // correctly, as from_chars does (Clinger 1990).
  {
    size_t i = s.front() == '-' ? 1 : 0, digits = 0, fraction = 0;
    uint64_t mantissa = 0;
    bool dot = false, fast = i < s.size();
    for (; fast && i < s.size(); ++i) {
      const char c = s[i];
      if (c >= '0' && c <= '9') {
        mantissa = mantissa * 10 + static_cast<uint64_t>(c - '0');
        ++digits;
        fraction += dot;
      } else if (c == '.' && !dot && digits > 0) {
        dot = true;
      } else {
        fast = false;
      }
    }
    if (fast && digits <= 15 && (!dot || fraction > 0)) {
      static constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7,
                                          1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
      double value = static_cast<double>(mantissa) / kPow10[fraction];
      return s.front() == '-' ? -value : value;
    }
  }
  // Anything finite starts with a digit, '.' or '-' (from_chars reads "inf" and "nan" too, which
  // are rejected below anyway).
  if (!((s.front() >= '0' && s.front() <= '9') || s.front() == '.' || s.front() == '-')) return std::nullopt;
  double value = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value, std::chars_format::general);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long> parseInteger(std::string_view text) {
  size_t b = 0, e = text.size();
  while (b < e && isXmlSpace(text[b])) ++b;
  while (e > b && isXmlSpace(text[e - 1])) --e;
  std::string_view s = text.substr(b, e - b);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  long value = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return value;
}

std::string normaliseSpace(std::string_view text) {
  const char* p = text.data();
  size_t n = text.size();
  // Already normal (the common case for ids and attribute values): one copy.
  bool normal = n == 0 || (!isXmlSpace(p[0]) && !isXmlSpace(p[n - 1]));
  for (size_t i = 0; normal && i < n; ++i)
    if (isXmlSpace(p[i]) && (p[i] != ' ' || isXmlSpace(p[i + 1]))) normal = false;  // p[n-1] is no space
  if (normal) return std::string(text);
  std::string out;
  appendNormalisedSpace(out, text, false);
  return out;
}

bool appendNormalisedSpace(std::string& out, std::string_view text, bool pending) {
  size_t old = out.size();
  out.resize(old + text.size() + 1);
  char* w = out.data() + old;
  char* const begin = out.data();
  for (char c : text) {
    if (isXmlSpace(c)) {
      pending = w != begin;
      continue;
    }
    if (pending) *w++ = ' ';
    pending = false;
    *w++ = c;
  }
  out.resize(static_cast<size_t>(w - begin));
  return pending;
}

namespace {
bool isLower(char c) { return c >= 'a' && c <= 'z'; }
// Upper-cases s[0, n) in place, from the first lower-case letter (first) on.
void upperFrom(char* s, size_t first, size_t n) {
  for (size_t i = first; i < n; ++i)
    if (isLower(s[i])) s[i] = static_cast<char>(s[i] - 'a' + 'A');
}
}  // namespace

void assignUpper(std::string& out, std::string_view text) {
  setText(out, text);
  // Enum values are nearly always written in upper case already: a read-only pass finds that,
  // and the copy then needs no second pass with stores.
  size_t first = 0;
  while (first < text.size() && !isLower(text[first])) ++first;
  if (first < text.size()) upperFrom(out.data(), first, out.size());
}

std::string toUpper(std::string_view text) {
  std::string out(text);
  upperFrom(out.data(), 0, out.size());
  return out;
}

}  // namespace anima::markup::detail
