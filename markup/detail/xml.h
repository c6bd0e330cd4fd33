#pragma once
// Private to markup/: safe XML loading on top of pugixml, source positions, namespaces.
// pugixml never expands DTDs or reads external entities; on top of that we reject NUL bytes,
// invalid UTF-8 and nesting deeper than kMaxDepth, before any reader walks the tree.

#include <pugixml.hpp>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "markup/diagnostics.h"
#include "markup/names.h"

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

// A loaded document. pugixml parses one private copy in place; positions are recovered from
// the caller's bytes, which must outlive the XmlSource (readDocument keeps both on its stack).
class XmlSource {
 public:
  // Returns false (and reports PARSING_FAILURE errors) when the bytes are not a well-formed,
  // valid-UTF-8, NUL-free XML document of bounded depth.
  bool load(std::string_view bytes, const std::string& file, Diagnostics& out);

  pugi::xml_node root() const { return doc_.document_element(); }
  const std::string& file() const { return file_; }
  std::string_view text() const { return text_; }

  // Position of the element's `<`.
  SourcePos pos(pugi::xml_node node) const;
  // Position of a name pugixml parsed in place (an element's or attribute's), read from where
  // it lies in the buffer; the element's position when the name is not in the buffer.
  SourcePos posOfName(const char* name, pugi::xml_node element) const {
    if (name >= buffer_ && name < buffer_ + buffer_size_) return lines_.at(static_cast<size_t>(name - buffer_));
    return posOfNameElsewhere(name, element);
  }
  // Position of the first character of the attribute's name in the start tag; falls back to
  // the element when the attribute cannot be found.
  SourcePos pos(pugi::xml_node node, pugi::xml_attribute attr) const;
  // pos(element) given the element's name() already in hand.
  SourcePos posOfElement(pugi::xml_node element, const char* name) const {
    if (name > buffer_ && name < buffer_ + buffer_size_) {
      size_t o = static_cast<size_t>(name - buffer_);
      while (o > 0 && text_[o] != '<') --o;
      return lines_.at(o);
    }
    return pos(element);
  }
  SourcePos posOfOffset(size_t offset) const { return lines_.at(offset); }
  // Bytes of source from the element's name to the next node in document order (to the end
  // of the buffer when none follows), or 0 when unknown: at least the length of any text
  // inside the element, so enough to reserve for it.
  size_t sourceSpan(pugi::xml_node element) const;

  // White-space-only text nodes (the indentation between elements) are left out of the tree of
  // a <bml>/<act> document parsed on load's fast path, which builds the tree faster without
  // them. Only a reader of text can tell: the BML reader reads text (speech) only where it
  // asks mayHoldWhitespaceText and, where one may be missing, withWhitespaceText. pugixml's
  // tree is otherwise the same, and the depth check never walks such a tree.
  bool whitespaceTextDropped() const { return whitespace_dropped_; }
  // The element of the document as pugixml parses it with its white-space-only text nodes: the
  // element itself unless whitespaceTextDropped(), else the element at the same offset of a
  // second parse, made on the first call. Its subtree holds every node of element's, and the
  // white-space-only text between them. Names and values in it have positions (posOfName,
  // posOfElement, pos) as the first tree's do.
  pugi::xml_node withWhitespaceText(pugi::xml_node element) const;
  // Whether source bytes [from, to) may hold a white-space-only text node: a '>' followed by
  // white space and a '<'. False means none lies there; true may also be a '>' in text.
  bool mayHoldWhitespaceText(size_t from, size_t to) const;
  // Offset in the source of a name or value pugixml parsed in place, npos when it is not in
  // the buffer.
  size_t offsetOf(const char* p) const {
    return p >= buffer_ && p < buffer_ + buffer_size_ ? static_cast<size_t>(p - buffer_) : std::string_view::npos;
  }

 private:
  // An entity reference other than the five XML predefines (`&lol9;`), outside markup, comments,
  // CDATA and the DOCTYPE: offset of its '&' and its length up to and including the ';'.
  struct EntityReference {
    size_t offset, size;
  };
  static std::vector<EntityReference> undeclaredEntityReferences(std::string_view text);
  static constexpr char kEntityMark = '\xFF';
  // DTD_NOT_PROCESSED when a DOCTYPE before the root declares entities.
  void warnAboutDoctype(Diagnostics& out) const;
  // ENTITY_NOT_EXPANDED for each reference, and each '&' in buffer_ made kEntityMark.
  void leaveOutEntities(const std::vector<EntityReference>& refs, Diagnostics& out);
  // Takes each marked reference out of the parsed text and attribute values.
  void removeMarkedEntities();
  SourcePos posOfNameElsewhere(const char* name, pugi::xml_node element) const;
  // Copies the caller's bytes to out (buffer_size_ of them) with tabs and newlines made spaces.
  void copySpacedOut(char* out) const;
  std::string_view text_;  // the caller's bytes, untouched
  // pugixml's in-place copy: in inline_ when the document fits (a typical block does), so that
  // reading one allocates nothing for it.
  static constexpr size_t kInlineBytes = 4096;
  char* buffer_ = nullptr;
  size_t buffer_size_ = 0;
  std::unique_ptr<char[]> heap_;
  char inline_[kInlineBytes];
  std::string file_;
  pugi::xml_document doc_;
  LineIndex lines_;
  bool indexed_ = false;
  bool whitespace_dropped_ = false;
  unsigned options_ = 0;  // pugixml's parse options of doc_
  // withWhitespaceText's parse, with its own copy of the bytes.
  struct Whitespaced {
    std::unique_ptr<char[]> buffer;
    pugi::xml_document doc;
  };
  mutable std::unique_ptr<Whitespaced> whitespaced_;
};

// Namespace URI bound to the element's prefix (or the default namespace), walking ancestors.
// Empty when unbound.
std::string_view namespaceOf(pugi::xml_node node);
std::string_view namespaceOfPrefix(pugi::xml_node node, std::string_view prefix);
using markup::sameName;

// A name and its part after the prefix, measured in one pass (no strlen, no second scan).
struct SplitName {
  std::string_view qualified;
  std::string_view local;  // qualified without "prefix:"
};
inline SplitName splitName(const char* name) {
  // Up to the first ':' (nearly always the end), then on to the end: one test per byte each.
  size_t n = 0;
  while (name[n] != 0 && name[n] != ':') ++n;
  if (name[n] == 0) return {std::string_view(name, n), std::string_view(name, n)};
  const size_t local = ++n;
  while (name[n] != 0) ++n;
  return {std::string_view(name, n), std::string_view(name + local, n - local)};
}

// A name or value of a few bytes, measured by a loop: strlen's setup costs more than the bytes.
// Two bytes a step, which also keeps the compiler from turning the loop back into strlen.
inline std::string_view shortString(const char* s) {
  size_t n = 0;
  for (;; n += 2) {
    if (s[n] == 0) break;
    if (s[n + 1] == 0) {
      ++n;
      break;
    }
  }
  return {s, n};
}

// Local name without prefix. Names are short: a loop beats memchr.
inline std::string_view localName(std::string_view qualified) {
  for (size_t i = 0; i < qualified.size(); ++i)
    if (qualified[i] == ':') return qualified.substr(i + 1);
  return qualified;
}
inline std::string_view localName(const char* qualified) { return splitName(qualified).local; }
std::string_view prefixOf(std::string_view qualified);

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
