#pragma once
// Private to markup/: the text utilities every reader uses on attribute values and text: strict
// numbers, XML white-space normalisation, upper-casing, and filling the IR's short strings.

#include <optional>
#include <string>
#include <string_view>

namespace anima::markup::detail {

// Strict number parsing for user attributes (pugixml's as_double silently accepts garbage).
// Accepts optional surrounding whitespace; rejects NaN, infinities and trailing junk.
std::optional<double> parseNumber(std::string_view text);
std::optional<long> parseInteger(std::string_view text);
// parseInteger's value when text is that value as std::to_string writes it (one to nine digits,
// no sign, no white space, no leading zero), so that a reader keeps text as the canonical form
// without formatting the number again; nullopt otherwise, and the caller takes the general path.
inline std::optional<long> canonicalInteger(std::string_view text) {
  const size_t n = text.size();
  if (n == 0 || n > 9 || (text[0] == '0' && n > 1)) return std::nullopt;
  long value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + (c - '0');
  }
  return value;
}

inline bool isXmlSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Collapses runs of XML whitespace to single spaces and trims both ends.
std::string normaliseSpace(std::string_view text);
// Streaming form: appends text to out, collapsing whitespace as normaliseSpace would over the
// concatenation of every piece appended so far. pending (the previous piece ended in white
// space after content) is passed in and returned. A space still pending at the end is dropped.
bool appendNormalisedSpace(std::string& out, std::string_view text, bool pending);
// The text normaliseSpace returns, without a copy when the text is already normal (ids,
// lexemes, numbers, nearly every attribute value): a view of text, else of scratch.
inline std::string_view normalisedView(std::string_view text, std::string& scratch) {
  const size_t n = text.size();
  if (n == 0) return text;
  if (!isXmlSpace(text[0]) && !isXmlSpace(text[n - 1])) {
    size_t i = 1;
    for (; i + 1 < n; ++i) {
      const char c = text[i];
      if (static_cast<unsigned char>(c) > ' ') continue;
      if (isXmlSpace(c) && (c != ' ' || isXmlSpace(text[i + 1]))) break;
    }
    if (i + 1 >= n) return text;
  }
  scratch.clear();
  appendNormalisedSpace(scratch, text, false);
  return scratch;
}
// out = text, the way a reader fills the IR's short strings: libstdc++'s append takes a shorter
// path than assign (which first checks whether text lies inside out). text must not.
inline void setText(std::string& out, std::string_view text) {
  out.clear();
  out.append(text.data(), text.size());
}
std::string toUpper(std::string_view text);
// out = toUpper(text), reusing out's storage.
void assignUpper(std::string& out, std::string_view text);

}  // namespace anima::markup::detail
