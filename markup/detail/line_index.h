#pragma once
// Private to markup/: the line index of a document (offset -> line and column, DESIGN.md
// "Diagnostic positions"), built in the same pass that validates the bytes (no NUL, valid UTF-8)
// and counts what XmlSource::load needs to choose its parse.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "markup/diagnostics.h"

namespace anima::markup::detail {

inline constexpr int kMaxDepth = 256;
// The fewest bytes of a well-formed document with a node nested deeper than kMaxDepth: the root
// and kMaxDepth elements inside it, each with content ("<a>" and "</a>", seven bytes), around one
// byte of text. A shorter document needs no depth check.
inline constexpr size_t kMinTooDeepBytes = 7 * (kMaxDepth + 1) + 1;

// Line starts of a buffer, for offset -> (line, column) by binary search. Columns count UTF-8
// code points, so a tab is one column.
// Positions are asked for in document order, so the last line found is tried first and a
// column in an all-ASCII text is a subtraction.
class LineIndex {
 public:
  struct Scan {
    size_t bad = std::string_view::npos;  // offset of the first NUL byte or invalid UTF-8 sequence
    bool nul = false;                     // the byte at bad is a NUL
    // '<' before bad (all of them when the text is valid), for a text of at least
    // kMinTooDeepBytes; a shorter one is not counted in full.
    size_t angle_brackets = 0;
    // A '&' or a '\r' before bad: without either, pugixml's parse_escapes and parse_eol would
    // change nothing, and it parses faster without them.
    bool amp_or_cr = false;
  };
  // Indexes text in the same pass that validates it: the text is scanned once, stopping at the
  // first bad byte (whose position can still be asked for).
  Scan build(std::string_view text);
  // Writes a space over each newline of copy, a copy of the text indexed.
  void spaceOutLineBreaks(char* copy) const;
  SourcePos at(size_t offset) const {
    // Most positions are asked for on the line of the one before (an element's attributes)
    // or on the next line (the next element): answered here without a search. The two
    // sentinels after the last line start (Starts::seal) spare the bounds checks.
    if (ascii_) {
      const size_t* const line = starts_.begin() + hint_;
      if (offset >= line[0]) {
        if (offset < line[1]) return {static_cast<uint32_t>(hint_ + 1), static_cast<uint32_t>(offset - line[0] + 1)};
        if (offset < line[2]) {
          ++hint_;
          return {static_cast<uint32_t>(hint_ + 1), static_cast<uint32_t>(offset - line[1] + 1)};
        }
      }
    }
    return search(offset);
  }

 private:
  // Bytes [i, stop) one at a time (a UTF-8 sequence may run past stop). Returns the offset
  // reached, or npos after setting scan.bad.
  size_t scanBytes(size_t i, size_t stop, Scan& scan);
  SourcePos search(size_t offset) const;

  std::string_view text_;
  // Offsets of line starts: in the index itself for a document of up to kInline lines (no
  // allocation), else on the heap.
  class Starts {
   public:
    Starts() = default;
    Starts(const Starts&) = delete;  // data_ may point into the object itself
    Starts& operator=(const Starts&) = delete;
    size_t operator[](size_t i) const { return data_[i]; }
    size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }
    const size_t* begin() const { return data_; }
    const size_t* end() const { return data_ + size_; }
    // bytes: the text's size, for a first guess at the heap's capacity.
    void reset(size_t bytes) {
      heap_.clear();
      data_ = inline_;
      size_ = 0;
      capacity_ = kInline;
      bytes_ = bytes;
    }
    // A store and an increment: the scan calls this for every line.
    void push_back(size_t offset) {
      if (size_ == capacity_) grow();
      data_[size_++] = offset;
    }
    // Writes end twice after the last entry, not counted in size(): read as the starts of two
    // lines after the last, they make at()'s tries of a line and the next need no bounds check.
    void seal(size_t end) {
      while (capacity_ - size_ < 2) grow();
      data_[size_] = data_[size_ + 1] = end;
    }

   private:
    void grow();
    static constexpr size_t kInline = 64;
    size_t inline_[kInline];
    size_t* data_ = inline_;
    size_t size_ = 0;
    size_t capacity_ = kInline;
    size_t bytes_ = 0;
    std::vector<size_t> heap_;
  };
  Starts starts_;
  bool ascii_ = false;       // no byte >= 0x80: a column is the byte distance from the line start
  mutable size_t hint_ = 0;  // index into starts_ of the line last found
  // The last column counted on a line with non-ASCII text: the next position on that line
  // counts on from it, so a long line with many positions costs its length once, not once per
  // position.
  mutable size_t column_line_ = std::string_view::npos, column_offset_ = 0;
  mutable uint32_t column_ = 1;
};

}  // namespace anima::markup::detail
