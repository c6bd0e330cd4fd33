// The line index's scan: SSE2 over sixty-four and sixteen bytes while they are ASCII without NUL,
// byte by byte (UTF-8 decoding) elsewhere.
#include "markup/detail/line_index.h"

#include <algorithm>
#include <bit>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace anima::markup::detail {

size_t LineIndex::scanBytes(size_t i, size_t stop, Scan& scan) {
  const auto* p = reinterpret_cast<const unsigned char*>(text_.data());
  const size_t n = text_.size();
  while (i < stop) {
    unsigned char c = p[i];
    if (c == 0) {
      scan.nul = true;
      break;
    }
    if (c < 0x80) {
      scan.angle_brackets += c == '<';
      scan.amp_or_cr = scan.amp_or_cr || c == '&' || c == '\r';
      if (c == '\n') starts_.push_back(i + 1);
      ++i;
      continue;
    }
    ascii_ = false;
    size_t len;
    uint32_t cp;
    if ((c & 0xE0) == 0xC0) { len = 2; cp = c & 0x1F; }
    else if ((c & 0xF0) == 0xE0) { len = 3; cp = c & 0x0F; }
    else if ((c & 0xF8) == 0xF0) { len = 4; cp = c & 0x07; }
    else break;
    if (i + len > n) break;
    size_t k = 1;
    for (; k < len && (p[i + k] & 0xC0) == 0x80; ++k) cp = (cp << 6) | (p[i + k] & 0x3F);
    if (k < len || (len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) ||
        cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
      break;
    i += len;
  }
  if (i >= stop) return i;
  scan.bad = i;
  return std::string_view::npos;
}

void LineIndex::Starts::grow() {
  if (data_ == inline_) {
    heap_.resize(std::max(bytes_ / 32 + 2, 2 * kInline));
    std::copy(inline_, inline_ + size_, heap_.begin());
  } else {
    heap_.resize(2 * heap_.size());
  }
  data_ = heap_.data();
  capacity_ = heap_.size();
}

LineIndex::Scan LineIndex::build(std::string_view text) {
  text_ = text;
  hint_ = 0;
  column_line_ = std::string_view::npos;
  starts_.reset(text.size());
  starts_.push_back(0);
  ascii_ = true;
  Scan scan;
  const size_t n = text.size();
  size_t i = 0;
#if defined(__SSE2__)
  // Whole vectors while the bytes are ASCII without NUL (nearly every chunk of markup); a chunk
  // with anything else goes byte by byte.
  const char* p = text.data();
  const bool count_angles = n >= kMinTooDeepBytes;  // a short text needs no depth check (Scan)
  const __m128i zero = _mm_setzero_si128(), lt = _mm_set1_epi8('<'), nl = _mm_set1_epi8('\n');
  const __m128i amp = _mm_set1_epi8('&'), cr = _mm_set1_epi8('\r');
  auto special = [&](__m128i v) { return _mm_or_si128(_mm_cmpeq_epi8(v, amp), _mm_cmpeq_epi8(v, cr)); };
  __m128i specials = zero;  // lanes that have seen a '&' or a '\r'
  // '<' are counted per byte lane (at most 255 between flushes; no popcnt in baseline x86-64).
  __m128i lanes = zero;
  size_t angle_brackets = 0;
  unsigned chunks = 0;  // the most any lane may have counted since the last flush
  auto flush = [&] {
    const __m128i sums = _mm_sad_epu8(lanes, zero);
    angle_brackets += static_cast<size_t>(_mm_cvtsi128_si32(sums)) + static_cast<size_t>(_mm_extract_epi16(sums, 4));
    lanes = zero;
    chunks = 0;
  };
  // Sixty-four bytes per step while they are all good: one test for four chunks and one
  // newline mask, so the loop's own cost is paid once per four chunks. Sixty-four bytes with a
  // bad byte (and the last few bytes) go sixteen at a time.
  for (;;) {
    while (i + 64 <= n) {
      const auto* q = reinterpret_cast<const __m128i*>(p + i);
      const __m128i v0 = _mm_loadu_si128(q), v1 = _mm_loadu_si128(q + 1), v2 = _mm_loadu_si128(q + 2),
                    v3 = _mm_loadu_si128(q + 3);
      const __m128i high = _mm_or_si128(_mm_or_si128(v0, v1), _mm_or_si128(v2, v3));
      const __m128i low = _mm_min_epu8(_mm_min_epu8(v0, v1), _mm_min_epu8(v2, v3));
      if (_mm_movemask_epi8(_mm_or_si128(high, _mm_cmpeq_epi8(low, zero))) != 0) break;  // a byte >= 0x80 or a NUL
      specials = _mm_or_si128(specials, _mm_or_si128(_mm_or_si128(special(v0), special(v1)),
                                                     _mm_or_si128(special(v2), special(v3))));
      if (count_angles) {
        if (chunks > 255 - 4) flush();
        chunks += 4;
        lanes = _mm_sub_epi8(_mm_sub_epi8(lanes, _mm_cmpeq_epi8(v0, lt)), _mm_cmpeq_epi8(v1, lt));
        lanes = _mm_sub_epi8(_mm_sub_epi8(lanes, _mm_cmpeq_epi8(v2, lt)), _mm_cmpeq_epi8(v3, lt));
      }
      auto lines = static_cast<uint64_t>(static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v0, nl)))) |
                   static_cast<uint64_t>(static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v1, nl)))) << 16 |
                   static_cast<uint64_t>(static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v2, nl)))) << 32 |
                   static_cast<uint64_t>(static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v3, nl)))) << 48;
      for (; lines != 0; lines &= lines - 1) starts_.push_back(i + static_cast<size_t>(std::countr_zero(lines)) + 1);
      i += 64;
    }
    const size_t stop = i + 64 <= n ? i + 64 : n;
    while (i + 16 <= stop) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i));
      if (_mm_movemask_epi8(_mm_or_si128(v, _mm_cmpeq_epi8(v, zero))) != 0) {  // a byte >= 0x80 or a NUL
        i = scanBytes(i, i + 16, scan);
        if (i == std::string_view::npos) break;
        continue;
      }
      specials = _mm_or_si128(specials, special(v));
      if (count_angles) {
        if (chunks == 255) flush();
        ++chunks;
        lanes = _mm_sub_epi8(lanes, _mm_cmpeq_epi8(v, lt));
      }
      for (auto lines = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, nl))); lines != 0; lines &= lines - 1)
        starts_.push_back(i + static_cast<size_t>(std::countr_zero(lines)) + 1);
      i += 16;
    }
    if (i == std::string_view::npos || i + 16 > n) break;  // a bad byte, or fewer than 16 bytes left
  }
  // The last few bytes as the sixteen that end the text, those before i masked off.
  if (i != std::string_view::npos && i < n && n >= 16) {
    const size_t base = n - 16;
    const unsigned keep = (0xFFFFu << (i - base)) & 0xFFFFu;
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + base));
    if ((static_cast<unsigned>(_mm_movemask_epi8(_mm_or_si128(v, _mm_cmpeq_epi8(v, zero)))) & keep) == 0) {
      scan.amp_or_cr = scan.amp_or_cr || (static_cast<unsigned>(_mm_movemask_epi8(special(v))) & keep) != 0;
      if (count_angles)
        for (auto lts = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, lt))) & keep; lts != 0; lts &= lts - 1)
          ++angle_brackets;
      for (auto lines = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, nl))) & keep; lines != 0; lines &= lines - 1)
        starts_.push_back(base + static_cast<size_t>(std::countr_zero(lines)) + 1);
      i = n;
    }
  }
  flush();
  scan.angle_brackets += angle_brackets;
  scan.amp_or_cr = scan.amp_or_cr || _mm_movemask_epi8(specials) != 0;
#endif
  if (i < n) scanBytes(i, n, scan);  // the tail, unless a bad byte stopped the scan (i is npos)
  if (scan.bad != std::string_view::npos) ascii_ = false;  // its column is counted in code points
  starts_.seal(n + 1);  // past every offset of the last line (the text's end included)
  return scan;
}

void LineIndex::spaceOutLineBreaks(char* copy) const {
  for (size_t h = 1; h < starts_.size(); ++h) copy[starts_[h] - 1] = ' ';
}

SourcePos LineIndex::search(size_t offset) const {
  if (starts_.empty()) return {};
  offset = std::min(offset, text_.size());
  size_t h = hint_, count = starts_.size();
  if (starts_[h] <= offset) {
    // Forward: a few lines linearly, then binary search over the rest.
    size_t steps = 0;
    while (h + 1 < count && starts_[h + 1] <= offset && steps < 8) ++h, ++steps;
    if (h + 1 < count && starts_[h + 1] <= offset)
      h = static_cast<size_t>(std::upper_bound(starts_.begin() + h, starts_.end(), offset) - starts_.begin()) - 1;
  } else {
    h = static_cast<size_t>(std::upper_bound(starts_.begin(), starts_.begin() + h, offset) - starts_.begin()) - 1;
  }
  hint_ = h;
  size_t line = h + 1;  // 1-based
  size_t start = starts_[h];
  if (ascii_) return {static_cast<uint32_t>(line), static_cast<uint32_t>(offset - start + 1)};
  uint32_t column = 1;
  if (column_line_ == h && column_offset_ <= offset) {
    start = column_offset_;
    column = column_;
  }
  for (size_t i = start; i < offset; ++i)
    if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;
  column_line_ = h;
  column_offset_ = offset;
  column_ = column;
  return {static_cast<uint32_t>(line), column};
}

}  // namespace anima::markup::detail
