#pragma once
// Private to markup/: safe XML loading on top of pugixml, source positions, namespaces.
// pugixml never expands DTDs or reads external entities; on top of that we reject NUL bytes,
// invalid UTF-8 and nesting deeper than kMaxDepth, before any reader walks the tree.

#include <pugixml.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "markup/diagnostics.h"

namespace anima::markup::detail {

inline constexpr int kMaxDepth = 256;

// Line starts of a buffer, for offset -> (line, column) by binary search. Columns count UTF-8
// code points, so a tab is one column.
class LineIndex {
 public:
  explicit LineIndex(std::string_view text);
  SourcePos at(size_t offset) const;

 private:
  std::string_view text_;
  std::vector<size_t> starts_;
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
  // Position of the first character of the attribute's name in the start tag; falls back to
  // the element when the attribute cannot be found.
  SourcePos pos(pugi::xml_node node, pugi::xml_attribute attr) const;
  SourcePos posOfOffset(size_t offset) const { return lines_->at(offset); }

 private:
  std::string_view text_;  // the caller's bytes, untouched
  std::string buffer_;     // pugixml's in-place copy
  std::string file_;
  pugi::xml_document doc_;
  std::optional<LineIndex> lines_;
};

// Namespace URI bound to the element's prefix (or the default namespace), walking ancestors.
// Empty when unbound.
std::string_view namespaceOf(pugi::xml_node node);
std::string_view namespaceOfPrefix(pugi::xml_node node, std::string_view prefix);
// Local name without prefix.
std::string_view localName(std::string_view qualified);
std::string_view prefixOf(std::string_view qualified);

// Strict number parsing for user attributes (pugixml's as_double silently accepts garbage).
// Accepts optional surrounding whitespace; rejects NaN, infinities and trailing junk.
std::optional<double> parseNumber(std::string_view text);
std::optional<long> parseInteger(std::string_view text);

// Collapses runs of XML whitespace to single spaces and trims both ends.
std::string normaliseSpace(std::string_view text);
std::string toUpper(std::string_view text);

}  // namespace anima::markup::detail
