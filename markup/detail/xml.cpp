#include "markup/detail/xml.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>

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
