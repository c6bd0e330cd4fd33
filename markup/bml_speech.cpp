// Speech content (bml-1.0.md §5, §8, §12): <text> with <sync id> markers, the SSML description
// level (<speak> with <mark name>), and the pre-1.0 forms (text=, raw text, <tm id time>, ref=).
#include <climits>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>

#include "markup/detail/bml_context.h"

namespace anima::markup::detail {
namespace {

constexpr std::string_view kSsmlType = "application/ssml+xml";

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

struct TextCollector {
  std::string text;      // whitespace-normalised as it is collected (normaliseSpace of the whole)
  bool pending = false;  // white space after content not yet written
  uint32_t words = 0;
  bool in_word = false;
  IdSet marker_ids;

  // One pass over runs of white space and of other characters: words counted and white space
  // collapsed as normaliseSpace does over the concatenation of the pieces.
  void add(std::string_view piece) {
    size_t old = text.size();
    text.resize(old + piece.size() + 1);
    char* const begin = text.data();
    char* w = begin + old;
    const char* p = piece.data();
    const char* const end = p + piece.size();
    while (p < end) {
      if (isSpace(*p)) {
        pending = w != begin;
        in_word = false;
        while (++p < end && isSpace(*p)) {}
        continue;
      }
      const char* run = p;
      while (++p < end && !isSpace(*p)) {}
      if (!in_word) ++words;
      in_word = true;
      if (pending) *w++ = ' ';
      pending = false;
      std::memcpy(w, run, static_cast<size_t>(p - run));
      w += p - run;
    }
    text.resize(static_cast<size_t>(w - begin));
  }
};

// Walks container's subtree in document order (no recursion), taking text and markers.
// Nested <description> elements are skipped; so are the container's own children when
// skip_text_child is set (the pre-1.0 form, where a <text> child has been tried already).
bool collect(BmlContext& ctx, pugi::xml_node container, Behavior& beh, TextCollector& tc) {
  pugi::xml_node n = container.first_child();
  while (n) {
    bool descend = false;
    if (n.type() == pugi::node_pcdata || n.type() == pugi::node_cdata) {
      tc.add(n.value());
    } else if (n.type() == pugi::node_element) {
      std::string_view local = localName(n.name());
      pugi::xml_attribute id_attr;
      if (local == "sync" || local == "tm") id_attr = n.attribute("id");
      else if (local == "mark") id_attr = n.attribute("name");
      if (local == "tm")
        ctx.rewrite(Rewrite::TmMarkers, ctx.src.pos(n), "<tm id> markers read as <sync id> (time= is seconds after the speech start)");
      if (local == "mark" && container.name() != std::string_view("speak") && localName(container.name()) != "speak")
        ctx.rewrite(Rewrite::SsmlMark, ctx.src.pos(n), "<mark name> markers read as <sync id> (a leading \"speechId:\" is stripped)");
      if (local == "sync" || local == "tm" || local == "mark") {
        std::string_view raw = id_attr.value();  // lives as long as the source
        std::string id = normaliseSpace(raw);
        if (local == "mark") {
          size_t colon = id.rfind(':');
          if (colon != std::string::npos) id = id.substr(colon + 1);
        }
        if (id.empty()) {
          ctx.note("MARKER_WITHOUT_ID", ctx.src.pos(n), "speech marker <" + std::string(local) + "> has no id; ignored", beh.id);
        } else if (!(raw.ends_with(id) ? tc.marker_ids.insert(raw.substr(raw.size() - id.size()))
                                         : tc.marker_ids.insertCopy(id))) {
          ctx.note("DUPLICATE_MARKER", ctx.src.pos(n), "speech marker \"" + id + "\" appears twice; the first one counts", beh.id);
        } else {
          SpeechMarker& m = beh.markers.emplace_back();
          m.id = std::move(id);
          m.word_index = tc.words;
          m.pos = ctx.src.pos(n);
          if (pugi::xml_attribute t = n.attribute("time")) {
            std::optional<double> v = parseNumber(t.value());
            if (!v || *v < 0 || *v > 1.0e6) {
              ctx.error(BmlWarning::PARSING_FAILURE, ctx.src.pos(n, t),
                        "marker time=\"" + normaliseSpace(t.value()) + "\" is not a time in seconds; behaviour dropped", beh.id);
              beh.markers.pop_back();
              return false;
            }
            m.time_s = *v;
          }
        }
      } else if (local != "description") {
        descend = true;  // SSML prosody, Greta pitchaccent/boundary, MaryXML phrases: their text counts
      }
    }
    if (descend && n.first_child()) {
      n = n.first_child();
      continue;
    }
    while (n && n != container && !n.next_sibling()) n = n.parent();
    if (!n || n == container) break;
    n = n.next_sibling();
  }
  return true;
}

// The highest-priority description this reader supports (SSML), or null.
pugi::xml_node bestDescription(pugi::xml_node el) {
  pugi::xml_node best;
  long best_priority = LONG_MIN;
  for (pugi::xml_node c = el.first_child(); c; c = c.next_sibling()) {
    if (c.type() != pugi::node_element || localName(c.name()) != "description") continue;
    if (normaliseSpace(c.attribute("type").value()) != kSsmlType) continue;
    pugi::xml_attribute p = c.attribute("priority");
    if (!p) p = c.attribute("level");
    long priority = parseInteger(p.value()).value_or(0);
    if (!best || priority > best_priority) {
      best = c;
      best_priority = priority;
    }
  }
  return best;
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
  pugi::xml_node text_el;
  for (pugi::xml_node c = el.first_child(); c; c = c.next_sibling())
    if (c.type() == pugi::node_element && localName(c.name()) == "text") {
      text_el = c;
      break;
    }
  if (pugi::xml_node desc = bestDescription(el)) {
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
  beh.text = std::move(tc.text);
  checkAudio(ctx, el, beh);
  return true;
}

}  // namespace anima::markup::detail
