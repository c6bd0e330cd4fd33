#pragma once
// Private to markup/: safe XML loading on top of pugixml, source positions, namespaces and names.
// pugixml never expands DTDs or reads external entities; on top of that we reject NUL bytes,
// invalid UTF-8 and nesting deeper than kMaxDepth, before any reader walks the tree, and leave
// undeclared entity references out of the text.

#include <pugixml.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "markup/detail/line_index.h"
#include "markup/detail/text.h"
#include "markup/diagnostics.h"
#include "markup/names.h"

namespace anima::markup::detail {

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

}  // namespace anima::markup::detail
