#pragma once
// Comparing the short names the IR is full of (ids, sync keys, lexemes): readers and the
// scheduler compare them by the thousand per block.

#include <cstring>
#include <string_view>

namespace anima::markup {

// a == b: the one equality for names in markup/ and scheduler/. std::string_view's == goes
// through a three-way compare that calls memcmp; for the few bytes of a typical name a byte loop
// is cheaper. The last byte goes first: the ids and markers of a block often share a prefix
// ("g1", "g2"; "tm1", "tm2") and differ at the end.
inline bool sameName(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  if (a.empty()) return true;
  if (a.back() != b.back()) return false;
  if (a.size() > 16) return std::memcmp(a.data(), b.data(), a.size()) == 0;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) return false;
  return true;
}

// The same against a literal: a compare of a known number of bytes, which the compiler inlines.
template <size_t N>
inline bool sameName(std::string_view a, const char (&literal)[N]) {
  return a.size() == N - 1 && std::memcmp(a.data(), literal, N - 1) == 0;
}

}  // namespace anima::markup
