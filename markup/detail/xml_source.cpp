// Loading a document (fast paths for the common BML block, a second parse that keeps white
// space when a reader asks for it, DTD and entity warnings), and positions from the line index.
#include "markup/detail/xml_source.h"

#include <algorithm>
#include <cstring>

namespace anima::markup::detail {
namespace {

// Whether the root element is an unprefixed <bml> or <act> (the BML reader's roots), read from
// the bytes before parsing: after white space and an XML declaration, nothing else (a comment, a
// DOCTYPE, a prefix) before it. False when in doubt.
bool startsWithBmlRoot(std::string_view text) {
  size_t i = 0;
  const auto skipSpace = [&] {
    while (i < text.size() && isXmlSpace(text[i])) ++i;
  };
  skipSpace();
  if (text.substr(i, 5) == "<?xml") {
    const size_t end = text.find("?>", i);
    if (end == std::string_view::npos) return false;
    i = end + 2;
    skipSpace();
  }
  const std::string_view tag = text.substr(i, 5);
  if (tag.size() < 5 || !(tag.starts_with("<bml") || tag.starts_with("<act"))) return false;
  return isXmlSpace(tag[4]) || tag[4] == '>' || tag[4] == '/';
}

bool isNameStart(unsigned char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':' || c >= 0x80; }
bool isNameChar(unsigned char c) { return isNameStart(c) || (c >= '0' && c <= '9') || c == '-' || c == '.'; }

// End of the construct starting at text[i] ('<'): past "-->", "]]>", "?>" or a DOCTYPE's '>'
// (after its internal subset), so that what lies inside is not read as markup; i + 1 otherwise.
size_t skipMarkup(std::string_view text, size_t i) {
  const auto past = [&](std::string_view end) {
    const size_t e = text.find(end, i + 2);
    return e == std::string_view::npos ? text.size() : e + end.size();
  };
  const std::string_view rest = text.substr(i);
  if (rest.starts_with("<!--")) return past("-->");
  if (rest.starts_with("<![CDATA[")) return past("]]>");
  if (rest.starts_with("<?")) return past("?>");
  if (rest.starts_with("<!DOCTYPE")) {
    const size_t open = text.find_first_of("[>", i);
    if (open == std::string_view::npos) return text.size();
    if (text[open] == '>') return open + 1;
    const size_t close = text.find("]", open);
    if (close == std::string_view::npos) return text.size();
    const size_t gt = text.find('>', close);
    return gt == std::string_view::npos ? text.size() : gt + 1;
  }
  return i + 1;
}

}  // namespace

std::vector<XmlSource::EntityReference> XmlSource::undeclaredEntityReferences(std::string_view text) {
  std::vector<EntityReference> out;
  for (size_t i = text.find_first_of("<&"); i < text.size(); i = text.find_first_of("<&", i)) {
    if (text[i] == '<') {
      i = skipMarkup(text, i);
      continue;
    }
    size_t k = i + 1;
    if (k < text.size() && isNameStart(static_cast<unsigned char>(text[k]))) {
      while (k < text.size() && isNameChar(static_cast<unsigned char>(text[k]))) ++k;
      const std::string_view name = text.substr(i + 1, k - i - 1);
      const bool predefined = name == "lt" || name == "gt" || name == "amp" || name == "quot" || name == "apos";
      if (k < text.size() && text[k] == ';' && !predefined) out.push_back({i, k + 1 - i});
    }
    i = k;
  }
  return out;
}

void XmlSource::warnAboutDoctype(Diagnostics& out) const {
  size_t i = 0;
  while (i < text_.size()) {
    while (i < text_.size() && isXmlSpace(text_[i])) ++i;
    if (i >= text_.size() || text_[i] != '<') return;
    const std::string_view rest = text_.substr(i);
    if (rest.starts_with("<!DOCTYPE")) {
      const size_t end = skipMarkup(text_, i);
      if (text_.substr(i, end - i).find("<!ENTITY") != std::string_view::npos)
        out.report(Severity::Warning, BmlWarning::None, "DTD_NOT_PROCESSED", file_, lines_.at(i),
                    "the DTD is not processed: the entities it declares are not expanded");
      return;
    }
    if (!rest.starts_with("<?") && !rest.starts_with("<!--")) return;  // the root element: no DOCTYPE
    i = skipMarkup(text_, i);
  }
}

void XmlSource::leaveOutEntities(const std::vector<EntityReference>& refs, Diagnostics& out) {
  for (const EntityReference& ref : refs) {
    // A byte that valid UTF-8 never holds: pugixml keeps it, and the walk below finds it.
    buffer_[ref.offset] = kEntityMark;
    out.report(Severity::Warning, BmlWarning::None, "ENTITY_NOT_EXPANDED", file_, lines_.at(ref.offset),
               "entity reference " + std::string(text_.substr(ref.offset, ref.size)) +
                   " is not expanded (no DTD is processed); it is left out",
               {});
  }
}

namespace {

// text without each kEntityMark up to and including the ';' that ends its reference.
std::string withoutMarkedEntities(std::string_view text, char mark) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != mark) {
      out += text[i];
      continue;
    }
    const size_t semicolon = text.find(';', i);
    i = semicolon == std::string_view::npos ? text.size() : semicolon;
  }
  return out;
}

}  // namespace

void XmlSource::removeMarkedEntities() {
  const auto marked = [](const char* value) { return std::strchr(value, kEntityMark) != nullptr; };
  for (pugi::xml_node n = doc_.first_child(); n;) {
    if ((n.type() == pugi::node_pcdata) && marked(n.value())) n.set_value(withoutMarkedEntities(n.value(), kEntityMark).c_str());
    if (n.type() == pugi::node_element)
      for (pugi::xml_attribute a = n.first_attribute(); a; a = a.next_attribute())
        if (marked(a.value())) a.set_value(withoutMarkedEntities(a.value(), kEntityMark).c_str());
    if (n.first_child()) {
      n = n.first_child();
      continue;
    }
    while (n && !n.next_sibling()) n = n.parent();
    if (n) n = n.next_sibling();
  }
}

bool XmlSource::load(std::string_view bytes, const std::string& file, Diagnostics& out) {
  file_ = file;
  text_ = bytes;
  whitespace_dropped_ = false;
  whitespaced_.reset();
  const LineIndex::Scan scan = lines_.build(text_);
  indexed_ = true;
  if (scan.bad != std::string_view::npos) {
    out.error(BmlWarning::PARSING_FAILURE, file_, lines_.at(scan.bad), scan.nul ? "NUL byte in document" : "invalid UTF-8 sequence");
    return false;
  }
  buffer_size_ = bytes.size();
  if (buffer_size_ <= kInlineBytes) {
    buffer_ = inline_;
  } else {
    heap_.reset(new char[buffer_size_]);
    buffer_ = heap_.get();
  }
  // parse_ws_pcdata keeps the spaces between speech markers; readers skip whitespace-only text.
  // No parse_doctype: a DOCTYPE is skipped, never expanded. parse_escapes and parse_eol only
  // act on a '&' or a '\r': a text with neither is parsed the same without them, and faster.
  // parse_wconv_attribute turns each tab, newline and '\r' of an attribute value into a space.
  const unsigned general = pugi::parse_cdata | pugi::parse_wconv_attribute | pugi::parse_ws_pcdata;
  unsigned options = general;
  bool spaced_out = false;  // the copy's tabs and newlines are spaces (below)
  std::vector<EntityReference> undeclared;
  if (scan.amp_or_cr) {
    options |= pugi::parse_escapes | pugi::parse_eol;
    if (buffer_size_ > 0) std::memcpy(buffer_, bytes.data(), buffer_size_);
    if (std::memchr(bytes.data(), '&', bytes.size()) != nullptr) undeclared = undeclaredEntityReferences(text_);
  } else if (startsWithBmlRoot(text_)) {
    // Without a '&' or a '\r', an attribute value is its bytes with tabs and newlines made
    // spaces: made so here, in the copy, pugixml's plain (cheaper) attribute scan gives the
    // same values. The copy's text nodes change too, which only the BML reader may see: it
    // reads text (speech) through white-space normalisation alone, where a tab or newline and
    // a space are the same.
    copySpacedOut(buffer_);
    options &= ~pugi::parse_wconv_attribute;
    spaced_out = true;
    // Nor are white-space-only text nodes made (whitespaceTextDropped), unless the depth check
    // below is to walk the tree: it counts text nodes as a level.
    if (text_.size() < kMinTooDeepBytes || scan.angle_brackets <= kMaxDepth) {
      options &= ~pugi::parse_ws_pcdata;
      whitespace_dropped_ = true;
    }
  } else if (buffer_size_ > 0) {
    std::memcpy(buffer_, bytes.data(), buffer_size_);
  }
  // pugixml would keep a reference it cannot expand as text ("&lol9;"): it is left out instead.
  if (!spaced_out) warnAboutDoctype(out);
  leaveOutEntities(undeclared, out);
  pugi::xml_parse_result result =
      doc_.load_buffer_inplace(buffer_, buffer_size_, options, pugi::encoding_utf8);
  if (result && !undeclared.empty()) removeMarkedEntities();
  if (!result && spaced_out) {
    // Parsed again as the general path would, so that a malformed document is reported
    // exactly as it is without the shortcut.
    std::memcpy(buffer_, bytes.data(), buffer_size_);
    options = general;
    whitespace_dropped_ = false;
    result = doc_.load_buffer_inplace(buffer_, buffer_size_, general, pugi::encoding_utf8);
  }
  options_ = options;
  if (!result) {
    size_t offset = result.offset < 0 ? 0 : static_cast<size_t>(result.offset);
    // A mismatched end tag is reported at its name; point at its '<' as for any element.
    offset = std::min(offset, text_.size());
    if (result.status == pugi::status_end_element_mismatch) {
      size_t lt = text_.rfind("</", offset);
      if (lt != std::string_view::npos && offset - lt <= 2 + 256) offset = lt;
    }
    out.error(BmlWarning::PARSING_FAILURE, file_, lines_.at(offset),
              std::string("malformed XML: ") + result.description());
    return false;
  }
  if (!doc_.document_element()) {
    out.error(BmlWarning::PARSING_FAILURE, file_, {1, 1}, "document has no root element");
    return false;
  }
  // Depth check without recursion. A node deeper than kMaxDepth has more than kMaxDepth element
  // ancestors, each opened by its own '<': with no more '<' than that in the text, no walk; nor
  // in a text too short to hold them (kMinTooDeepBytes).
  if (text_.size() < kMinTooDeepBytes || scan.angle_brackets <= kMaxDepth) return true;
  int depth = 0;
  for (pugi::xml_node n = doc_.document_element(); n;) {
    if (n.first_child()) {
      n = n.first_child();
      if (++depth > kMaxDepth) {
        out.error(BmlWarning::PARSING_FAILURE, file_, pos(n.parent()),
                  "document nested deeper than " + std::to_string(kMaxDepth) + " elements");
        return false;
      }
      continue;
    }
    while (n && !n.next_sibling()) {
      n = n.parent();
      --depth;
      if (depth < 0) break;
    }
    if (!n || depth < 0) break;
    n = n.next_sibling();
  }
  return true;
}

void XmlSource::copySpacedOut(char* out) const {
  std::memcpy(out, text_.data(), buffer_size_);
  lines_.spaceOutLineBreaks(out);
  if (std::memchr(out, '\t', buffer_size_) != nullptr) std::replace(out, out + buffer_size_, '\t', ' ');
}

bool XmlSource::mayHoldWhitespaceText(size_t from, size_t to) const {
  to = std::min(to, text_.size());
  for (size_t i = from; i < to; ++i) {
    if (text_[i] != '>') continue;
    size_t k = i + 1;
    while (k < to && isXmlSpace(text_[k])) ++k;
    if (k > i + 1 && k < to && text_[k] == '<') return true;
  }
  return false;
}

pugi::xml_node XmlSource::withWhitespaceText(pugi::xml_node element) const {
  if (!whitespace_dropped_ || !element) return element;
  const size_t offset = offsetOf(element.name());
  if (offset == std::string_view::npos) return element;
  if (!whitespaced_) {
    // The same bytes as the first parse, parsed with the same options and the white space.
    auto w = std::make_unique<Whitespaced>();
    w->buffer.reset(new char[buffer_size_]);
    copySpacedOut(w->buffer.get());
    w->doc.load_buffer_inplace(w->buffer.get(), buffer_size_, options_ | pugi::parse_ws_pcdata, pugi::encoding_utf8);
    whitespaced_ = std::move(w);
  }
  // The element whose name lies at the same offset, in document order.
  const char* const name = whitespaced_->buffer.get() + offset;
  const pugi::xml_node root = whitespaced_->doc.document_element();
  for (pugi::xml_node n = root; n;) {
    if (n.type() == pugi::node_element && n.name() == name) return n;
    if (pugi::xml_node child = n.first_child(); child) {
      n = child;
      continue;
    }
    while (n && n != root && !n.next_sibling()) n = n.parent();
    if (!n || n == root) break;
    n = n.next_sibling();
  }
  return element;  // not reached: both parses make the same elements
}

SourcePos XmlSource::posOfNameElsewhere(const char* name, pugi::xml_node element) const {
  if (whitespaced_) {
    const char* const begin = whitespaced_->buffer.get();
    if (name >= begin && name < begin + buffer_size_) return lines_.at(static_cast<size_t>(name - begin));
  }
  return pos(element);
}

SourcePos XmlSource::pos(pugi::xml_node node) const {
  if (!node || !indexed_) return {};
  size_t o;
  const char* name = node.name();
  if (node.type() == pugi::node_element && name >= buffer_ && name < buffer_ + buffer_size_) {
    // Parsed in place: the name lies at its offset in the source (offset_debug would say the same).
    o = static_cast<size_t>(name - buffer_);
  } else {
    ptrdiff_t offset = node.offset_debug();
    if (offset < 0) return {};
    o = static_cast<size_t>(offset);
  }
  if (node.type() == pugi::node_element) {
    // The offset is the name's; step back to the '<'.
    while (o > 0 && text_[o] != '<') --o;
  }
  return lines_.at(o);
}

size_t XmlSource::sourceSpan(pugi::xml_node element) const {
  const char* const begin = buffer_;
  const char* const end = begin + buffer_size_;
  const char* from = element.name();
  if (from < begin || from >= end) return 0;
  pugi::xml_node after;
  for (pugi::xml_node n = element; n && !after; n = n.parent()) after = n.next_sibling();
  if (!after) return static_cast<size_t>(end - from);
  // Parsed in place, a node's name or value points into the buffer, past everything before it.
  const char* to = after.type() == pugi::node_element ? after.name() : after.value();
  return to > from && to <= end ? static_cast<size_t>(to - from) : 0;
}

SourcePos XmlSource::pos(pugi::xml_node node, pugi::xml_attribute attr) const {
  if (!node || !attr || !indexed_) return pos(node);
  return posOfName(attr.name(), node);
}

std::string_view prefixOf(std::string_view qualified) {
  size_t colon = qualified.find(':');
  return colon == std::string_view::npos ? std::string_view{} : qualified.substr(0, colon);
}

std::string_view namespaceOfPrefix(pugi::xml_node node, std::string_view prefix) {
  std::string attr_name = prefix.empty() ? std::string("xmlns") : "xmlns:" + std::string(prefix);
  for (pugi::xml_node n = node; n && n.type() == pugi::node_element; n = n.parent()) {
    if (pugi::xml_attribute a = n.attribute(attr_name.c_str())) return a.value();
  }
  return {};
}

std::string_view namespaceOf(pugi::xml_node node) { return namespaceOfPrefix(node, prefixOf(node.name())); }

}  // namespace anima::markup::detail
