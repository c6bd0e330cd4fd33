// Speech content (bml-1.0.md §5, §8, §12): <text> with <sync id> markers, the SSML description
// level (<speak> with <mark name>), and the pre-1.0 forms (text=, raw text, <tm id time>, ref=).
#include <algorithm>
#include <climits>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>

#include "markup/detail/bml_context.h"

namespace anima::markup::detail {
namespace {

constexpr std::string_view kSsmlType = "application/ssml+xml";

struct TextCollector {
  // text[0, length) is the whitespace-normalised text so far (normaliseSpace of the whole);
  // text is written in place and trimmed to length by finish().
  std::string text;
  size_t length = 0;
  bool pending = false;  // white space after content not yet written
  uint32_t words = 0;
  bool in_word = false;
  IdSet marker_ids;

  void reserve(size_t bytes) {
    if (text.size() < length + bytes) text.resize(length + bytes);
  }
  // One pass over the piece: words counted and white space collapsed as normaliseSpace does
  // over the concatenation of the pieces.
  void add(std::string_view piece) {
    if (text.size() < length + piece.size() + 1) text.resize(std::max(2 * text.size(), length + piece.size() + 1));
    // Locals, not members: stores through w could alias them otherwise.
    char* const begin = text.data();
    char* w = begin + length;
    bool space = pending, inside = in_word;
    uint32_t count = words;
    const char* p = piece.data();
    const char* const end = p + piece.size();
    auto isText = [](char c) { return static_cast<unsigned char>(c) > ' ' || !isXmlSpace(c); };
    while (p < end) {
      if (!isText(*p)) {
        space = w != begin;
        inside = false;
        ++p;
        continue;
      }
      if (!inside) {
        // A word starts: space is only ever set together with inside = false.
        ++count;
        inside = true;
        if (space) *w++ = ' ';
        space = false;
      }
      do *w++ = *p++;
      while (p < end && isText(*p));
    }
    length = static_cast<size_t>(w - begin);
    pending = space;
    in_word = inside;
    words = count;
  }
  std::string finish() {
    text.resize(length);
    return std::move(text);
  }
};

// Walks container's subtree in document order (no recursion), taking text and markers.
// Nested <description> elements are skipped; so are the container's own children when
// skip_text_child is set (the pre-1.0 form, where a <text> child has been tried already).
bool collect(BmlContext& ctx, pugi::xml_node container, Behavior& beh, TextCollector& tc) {
  tc.reserve(ctx.src.sourceSpan(container));
  pugi::xml_node n = container.first_child();
  while (n) {
    bool descend = false;
    const pugi::xml_node_type type = n.type();
    if (type == pugi::node_pcdata || type == pugi::node_cdata) {
      tc.add(n.value());
    } else if (type == pugi::node_element) {
      const char* const qname = n.name();
      const std::string_view local = localName(qname);
      const bool is_mark = is(local, "mark"), is_tm = is(local, "tm");
      if (is_tm)
        ctx.rewrite(Rewrite::TmMarkers, ctx.src.posOfElement(n, qname), "<tm id> markers read as <sync id> (time= is seconds after the speech start)");
      if (is_mark && container.name() != std::string_view("speak") && localName(container.name()) != "speak")
        ctx.rewrite(Rewrite::SsmlMark, ctx.src.posOfElement(n, qname), "<mark name> markers read as <sync id> (a leading \"speechId:\" is stripped)");
      if (is(local, "sync") || is_tm || is_mark) {
        // The first id= (name= on <mark>) and the first time=, in one pass.
        pugi::xml_attribute id_attr, time_attr;
        const std::string_view id_name = is_mark ? "name" : "id";
        for (pugi::xml_attribute a = n.first_attribute(); a; a = a.next_attribute()) {
          const std::string_view name = a.name();
          if (!id_attr && sameName(name, id_name)) id_attr = a;
          else if (!time_attr && is(name, "time")) time_attr = a;
        }
        const std::string_view raw = id_attr.value();  // lives as long as the source
        std::string scratch;
        std::string_view id = normalisedView(raw, scratch);
        if (is_mark) {
          size_t colon = id.rfind(':');
          if (colon != std::string_view::npos) id = id.substr(colon + 1);
        }
        if (id.empty()) {
          ctx.note("MARKER_WITHOUT_ID", ctx.src.posOfElement(n, qname), "speech marker <" + std::string(local) + "> has no id; ignored", beh.id);
        } else if (!(raw.ends_with(id) ? tc.marker_ids.insert(raw.substr(raw.size() - id.size()))
                                         : tc.marker_ids.insertCopy(id))) {
          ctx.note("DUPLICATE_MARKER", ctx.src.posOfElement(n, qname), "speech marker \"" + std::string(id) + "\" appears twice; the first one counts", beh.id);
        } else {
          // A speech with markers usually has several: start with room for a few, not one.
          if (beh.markers.empty()) beh.markers.reserve(4);
          SpeechMarker& m = beh.markers.emplace_back();
          m.id = id;
          m.word_index = tc.words;
          m.pos = ctx.src.posOfElement(n, qname);
          if (time_attr) {
            std::optional<double> v = parseNumber(time_attr.value());
            if (!v || *v < 0 || *v > 1.0e6) {
              ctx.error(BmlWarning::PARSING_FAILURE, ctx.src.pos(n, time_attr),
                        "marker time=\"" + normaliseSpace(time_attr.value()) + "\" is not a time in seconds; behaviour dropped", beh.id);
              beh.markers.pop_back();
              return false;
            }
            m.time_s = *v;
          }
        }
      } else if (!is(local, "description")) {
        descend = true;  // SSML prosody, Greta pitchaccent/boundary, MaryXML phrases: their text counts
      }
    }
    if (descend) {
      if (pugi::xml_node child = n.first_child()) {
        n = child;
        continue;
      }
    }
    // Next in document order below container: a sibling, else an ancestor's sibling.
    for (;;) {
      if (pugi::xml_node next = n.next_sibling()) {
        n = next;
        break;
      }
      n = n.parent();
      if (!n || n == container) return true;
    }
  }
  return true;
}

// The first <text> child and the highest-priority description this reader supports (SSML),
// each null when there is none, in one pass over the children.
struct SpeechChildren {
  pugi::xml_node text;
  pugi::xml_node description;
};
SpeechChildren speechChildren(pugi::xml_node el) {
  SpeechChildren out;
  long best_priority = LONG_MIN;
  for (pugi::xml_node c = el.first_child(); c; c = c.next_sibling()) {
    if (c.type() != pugi::node_element) continue;
    const std::string_view local = localName(c.name());
    if (is(local, "text")) {
      if (!out.text) out.text = c;
      continue;
    }
    if (!is(local, "description")) continue;
    if (normaliseSpace(c.attribute("type").value()) != kSsmlType) continue;
    pugi::xml_attribute p = c.attribute("priority");
    if (!p) p = c.attribute("level");
    long priority = parseInteger(p.value()).value_or(0);
    if (!out.description || priority > best_priority) {
      out.description = c;
      best_priority = priority;
    }
  }
  return out;
}

void checkAudio(BmlContext& ctx, pugi::xml_node el, Behavior& beh) {
  pugi::xml_attribute ref = el.attribute("ref");
  if (!ref) return;
  beh.audio_ref = normaliseSpace(ref.value());
  if (beh.audio_ref.empty()) return;
  std::error_code ec;
  std::filesystem::path path(beh.audio_ref);
  if (path.is_relative() && !ctx.options.base_dir.empty()) path = std::filesystem::path(ctx.options.base_dir) / path;
  if (!std::filesystem::exists(path, ec))
    ctx.note("AUDIO_NOT_FOUND", ctx.src.pos(el, ref),
             "audio file \"" + beh.audio_ref + "\" not found; the speech is synthesised from its text", beh.id);
}

}  // namespace

bool readSpeechContent(BmlContext& ctx, pugi::xml_node el, Behavior& beh) {
  TextCollector tc;
  const SpeechChildren children = speechChildren(el);
  const pugi::xml_node text_el = children.text;
  if (pugi::xml_node desc = children.description) {
    pugi::xml_node speak = desc;
    for (pugi::xml_node c = desc.first_child(); c; c = c.next_sibling())
      if (c.type() == pugi::node_element && localName(c.name()) == "speak") speak = c;
    if (!collect(ctx, speak, beh, tc)) return false;
  } else if (text_el) {
    if (!collect(ctx, text_el, beh, tc)) return false;
  } else if (ctx.legacy()) {
    pugi::xml_attribute text_attr = el.attribute("text");
    if (!collect(ctx, el, beh, tc)) return false;
    if (text_attr) {
      tc = TextCollector{};
      tc.add(text_attr.value());
      ctx.rewrite(Rewrite::SpeechText, ctx.src.pos(el, text_attr), "speech text= read as <text>");
    } else {
      ctx.rewrite(Rewrite::SpeechText, ctx.src.pos(el), "speech text directly inside <speech> read as <text>");
    }
  } else {
    ctx.error(BmlWarning::PARSING_FAILURE, beh.pos, "<speech> needs a <text> child; behaviour dropped", beh.id);
    return false;
  }
  beh.text = tc.finish();
  checkAudio(ctx, el, beh);
  return true;
}

}  // namespace anima::markup::detail
