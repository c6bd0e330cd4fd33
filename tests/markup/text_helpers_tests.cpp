// The readers' text helpers (markup/detail/text.h): each fast path against the general form it
// stands for, on inputs chosen to fall on both sides of the fast path's conditions.
#include <doctest/doctest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "markup/detail/text.h"

namespace {

using anima::markup::detail::assignUpper;
using anima::markup::detail::canonicalInteger;
using anima::markup::detail::normalisedView;
using anima::markup::detail::normaliseSpace;
using anima::markup::detail::parseInteger;
using anima::markup::detail::parseNumber;
using anima::markup::detail::toUpper;

// Every string of up to max_length characters over alphabet.
std::vector<std::string> allStrings(const std::string& alphabet, size_t max_length) {
  std::vector<std::string> out{""};
  for (size_t len = 1; len <= max_length; ++len) {
    size_t total = 1;
    for (size_t k = 0; k < len; ++k) total *= alphabet.size();
    for (size_t code = 0; code < total; ++code) {
      std::string s;
      for (size_t k = 0, c = code; k < len; ++k, c /= alphabet.size()) s += alphabet[c % alphabet.size()];
      out.push_back(s);
    }
  }
  return out;
}

// Every string of length <= 4 over an alphabet with each kind of XML white space.
std::vector<std::string> smallStrings() { return allStrings("a \t\n\r", 4); }

// What parseNumber returned before its fast path: from_chars on the trimmed text.
std::optional<double> referenceNumber(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\n' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\n' || s.back() == '\r')) s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty() || !((s.front() >= '0' && s.front() <= '9') || s.front() == '.' || s.front() == '-')) return std::nullopt;
  double value = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value, std::chars_format::general);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

void checkNumber(const std::string& text) {
  CAPTURE(text);
  std::optional<double> got = parseNumber(text), want = referenceNumber(text);
  REQUIRE(got.has_value() == want.has_value());
  if (got) {
    CHECK(std::memcmp(&*got, &*want, sizeof(double)) == 0);  // bit for bit, so -0 stays -0
  }
}

}  // namespace

TEST_SUITE("markup") {

TEST_CASE("normalisedViewGivesWhatNormaliseSpaceGives") {
  for (const std::string& s : smallStrings()) {
    CAPTURE(s);
    std::string scratch;
    CHECK(std::string(normalisedView(s, scratch)) == normaliseSpace(s));
  }
}

TEST_CASE("parseNumberReadsShortDecimalsExactlyAsFromChars") {
  for (const char* text : {"0", "-0", "+0", "0.5", "-0.5", "1.", ".5", "-.5", "-", "+", ".", "1.2.3", "00012", "0.1",
                           "0.2", "0.3", "0.7", "1.1", "2.675", "123456789012345", "1234567890123456",
                           "0.000000000000001", "9.99999999999999", "99999999999999.9", "1e3", "1E-2", " 0.4 ",
                           "\t12\n", "0x10", "inf", "nan", "-inf", "1,5", "1 5", "12a", "999999999999999",
                           "0.123456789012345", "0.1234567890123456"})
    checkNumber(text);
  // Every short text over digits, a dot, signs, white space and a letter (one, three and five
  // characters take the short-number path, or just miss it).
  for (const std::string& text : allStrings("059.-+ e", 5)) checkNumber(text);
  // Random digit strings around the fast path's 15-digit limit, with the dot anywhere.
  uint64_t state = 88172645463325252ull;
  for (int k = 0; k < 20000; ++k) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    const size_t digits = 1 + state % 18;
    std::string text = (state >> 8) % 2 ? "-" : "";
    for (size_t d = 0; d < digits; ++d) text += static_cast<char>('0' + (state >> (10 + d * 3)) % 10);
    const size_t dot = (state >> 60) % (digits + 1);
    if (dot < digits) text.insert(text.size() - digits + dot, ".");
    checkNumber(text);
  }
}

TEST_CASE("canonicalIntegerIsParseIntegerOnTextsThatToStringWouldWrite") {
  // Every string of up to four characters over digits, signs, white space and a letter, then
  // random digit strings (with leading zeros) around the nine-digit limit.
  std::vector<std::string> texts = allStrings("0190+- x", 4);
  uint64_t state = 88172645463325252ull;
  for (int k = 0; k < 20000; ++k) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    std::string s;
    for (size_t d = 0, digits = 1 + state % 12; d < digits; ++d) s += static_cast<char>('0' + (state >> (8 + d * 4)) % 10);
    texts.push_back(s);
  }
  size_t fast = 0;
  for (const std::string& text : texts) {
    CAPTURE(text);
    const std::optional<long> got = canonicalInteger(text);
    if (!got) continue;
    ++fast;
    REQUIRE(parseInteger(text).has_value());
    CHECK(*got == *parseInteger(text));
    CHECK(std::to_string(*got) == text);
  }
  // And the texts to_string writes are all taken by the fast path, up to nine digits.
  for (long v : {0L, 1L, 2L, 9L, 10L, 100L, 999999L, 1000000L, 123456789L}) CHECK(canonicalInteger(std::to_string(v)) == v);
  CHECK(!canonicalInteger("1234567890"));
  CHECK(fast > 1000);
}

TEST_CASE("assignUpperAndToUpperUpperCaseAsciiLettersOnlyWhateverTheirPlace") {
  // Letters at the edges of the lower-case range and next to it, in every place, into strings
  // that held something before (assignUpper reuses its output).
  for (const std::string& text : allStrings("aAzZ`{@[_", 4)) {
    CAPTURE(text);
    std::string want = text;
    for (char& c : want)
      if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 32);
    std::string out = "previous value, longer than any input";
    assignUpper(out, text);
    CHECK(out == want);
    CHECK(toUpper(text) == want);
  }
}

}  // TEST_SUITE
