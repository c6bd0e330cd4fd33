// Speech content (bml-1.0.md §5, §8, §12): <text> with <sync id> markers, the SSML description
// level (<speak> with <mark name>, prosody, break, emphasis, say-as, sub: W3C SSML 1.1 §3.1-3.2),
// and the pre-1.0 forms (text=, raw text, <tm id time>, ref=).
#include <algorithm>
#include <bit>
#include <climits>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "markup/detail/bml_context.h"
#include "markup/detail/ssml.h"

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
#if defined(__SSE2__)
      // As many of the next sixteen bytes as come out as they go in (words between single
      // spaces, ending in a word) are copied at once, their words counted from a mask.
      if (end - p >= 16) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
        const auto other = static_cast<unsigned>(_mm_movemask_epi8(
            _mm_or_si128(_mm_or_si128(_mm_cmpeq_epi8(v, _mm_set1_epi8('\t')), _mm_cmpeq_epi8(v, _mm_set1_epi8('\n'))),
                         _mm_cmpeq_epi8(v, _mm_set1_epi8('\r')))));
        const auto spaces = static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_set1_epi8(' '))));
        // The first byte that is not copied as it is: other white space, a space before a
        // space, or a leading space that follows no word.
        const unsigned stop = other | (spaces & (spaces >> 1)) | (inside ? 0u : spaces & 1u);
        auto k = static_cast<unsigned>(std::countr_zero(stop | 0x10000u));
        if (k > 0 && ((spaces >> (k - 1)) & 1u) != 0) --k;  // a space is copied only before a word
        if (k > 0) {
          const unsigned text_bytes = ~spaces & ((1u << k) - 1);
          unsigned starts = text_bytes & ~((text_bytes << 1) | (inside ? 1u : 0u));
          if (space) *w++ = ' ';  // pending only after white space, so before a word starting here
          _mm_storeu_si128(reinterpret_cast<__m128i*>(w), v);  // room: the text grows by at most one byte
          w += k;
          p += k;
          // Bits set in starts, without popcnt (not in baseline x86-64).
          starts = starts - ((starts >> 1) & 0x5555u);
          starts = (starts & 0x3333u) + ((starts >> 2) & 0x3333u);
          starts = (starts + (starts >> 4)) & 0x0F0Fu;
          count += (starts + (starts >> 8)) & 0x1Fu;
          inside = true;
          space = false;
          continue;
        }
      }
#endif
      if (!isText(*p)) {
        space = w != begin;
        inside = false;
        do ++p;
        while (p < end && !isText(*p));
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

// Markers: their content is not read as speech text.
bool isMarker(std::string_view local) { return sameName(local, "sync") || sameName(local, "tm") || sameName(local, "mark"); }

// SSML elements whose content is read as it is, with no prosody of their own (§3.1, §3.2).
bool isPlainSsml(std::string_view local) {
  for (const std::string_view e : {"speak", "p", "s", "paragraph", "sentence", "voice", "lang", "token", "w", "audio"})
    if (sameName(local, e)) return true;
  return false;
}
// SSML elements whose content is not speech (§3.1.5-3.1.6 lexicon, meta, metadata; audio's desc).
bool isSilentSsml(std::string_view local) {
  return sameName(local, "lexicon") || sameName(local, "lookup") || sameName(local, "meta") ||
         sameName(local, "metadata") || sameName(local, "desc");
}

// SSML spans still open while the walk is inside their element: prosody[first, end) of beh
// close when the walk leaves the element.
struct OpenSsml {
  pugi::xml_node element;
  size_t first, end;
};

enum class SsmlStep : uint8_t { Descend, SkipContent };

struct SsmlWalk {
  BmlContext& ctx;
  Behavior& beh;
  std::vector<OpenSsml> open;

  void badValue(pugi::xml_node el, pugi::xml_attribute a, std::string_view expected) {
    ctx.note("SSML_BAD_VALUE", ctx.src.pos(el, a),
             "SSML <" + std::string(localName(el.name())) + "> " + a.name() + "=\"" + normaliseSpace(a.value()) +
                 "\" is not " + std::string(expected) + "; ignored",
             beh.id);
  }
  void span(std::string_view kind, std::string value, double scale, uint32_t word) {
    ProsodySpan& p = beh.prosody.emplace_back();
    p.first_word = word;
    p.end_word = word;
    p.kind = std::string(kind);
    p.value = std::move(value);
    p.scale = scale;
  }
  void pitchSpan(pugi::xml_node el, pugi::xml_attribute a, std::string_view kind, uint32_t word) {
    const std::optional<SsmlPitch> pitch = ssmlPitch(a.value());
    if (!pitch) return badValue(el, a, "a pitch (x-low..x-high, +20%, +2st, 120Hz)");
    span(kind, normaliseSpace(a.value()), pitch->scale, word);
  }

  // One SSML element met at word `word`: its spans opened, its break or alias taken.
  SsmlStep enter(pugi::xml_node el, std::string_view local, TextCollector& tc) {
    const uint32_t word = tc.words;
    const size_t first = beh.prosody.size();
    if (sameName(local, "prosody")) {
      for (pugi::xml_attribute a = el.first_attribute(); a; a = a.next_attribute()) {
        const std::string_view name = localName(a.name());
        if (sameName(name, "rate")) {
          if (const std::optional<double> r = ssmlRateScale(a.value())) span("rate", normaliseSpace(a.value()), *r, word);
          else badValue(el, a, "a rate (x-slow..x-fast, 150%, +20%, 1.5)");
        } else if (sameName(name, "pitch")) {
          pitchSpan(el, a, "pitch", word);
        } else if (sameName(name, "range")) {
          pitchSpan(el, a, "range", word);
        } else if (sameName(name, "volume")) {
          if (const std::optional<double> v = ssmlVolumeScale(a.value())) span("volume", normaliseSpace(a.value()), *v, word);
          else badValue(el, a, "a volume (silent..x-loud, +6dB, +10%, 0..100)");
        } else if (sameName(name, "contour") || sameName(name, "duration")) {
          ctx.note("SSML_NOT_SUPPORTED", ctx.src.pos(el, a),
                   std::string("SSML <prosody> ") + a.name() + "= is not supported; ignored", beh.id);
        }
      }
    } else if (sameName(local, "emphasis")) {
      pugi::xml_attribute level = el.attribute("level");
      if (level && !isSsmlEmphasisLevel(level.value())) {
        badValue(el, level, "an emphasis level (strong, moderate, none, reduced)");
        span("emphasis", "moderate", 1.0, word);
      } else {
        span("emphasis", level ? normaliseSpace(level.value()) : std::string("moderate"), 1.0, word);
      }
    } else if (sameName(local, "break")) {
      // §3.2.3: time wins over strength; a break with neither is a medium one.
      std::optional<double> seconds = 0.5;
      if (pugi::xml_attribute t = el.attribute("time")) {
        seconds = ssmlBreakTime_s(t.value());
        if (!seconds) badValue(el, t, "a time (500ms, 1s)");
      } else if (pugi::xml_attribute st = el.attribute("strength")) {
        seconds = ssmlBreakStrength_s(st.value());
        if (!seconds) badValue(el, st, "a break strength (none, x-weak..x-strong)");
      }
      if (seconds && *seconds > 0.0) span("break", secondsText(*seconds), 1.0, word);
      return SsmlStep::SkipContent;
    } else if (sameName(local, "say-as")) {
      span("say-as", normaliseSpace(el.attribute("interpret-as").value()), 1.0, word);
    } else if (sameName(local, "phoneme")) {
      span("phoneme", normaliseSpace(el.attribute("ph").value()), 1.0, word);
    } else if (sameName(local, "sub")) {
      // §3.1.10: the alias is spoken instead of the content.
      if (pugi::xml_attribute alias = el.attribute("alias"); alias && !normaliseSpace(alias.value()).empty()) {
        tc.pending = tc.length > 0;
        tc.in_word = false;
        tc.add(alias.value());
        tc.pending = true;
        tc.in_word = false;
        return SsmlStep::SkipContent;
      }
    } else if (isSilentSsml(local) || sameName(local, "description")) {
      return SsmlStep::SkipContent;
    } else if (!isPlainSsml(local)) {
      ctx.note("SSML_NOT_SUPPORTED", ctx.src.posOfElement(el, el.name()),
               "SSML element <" + std::string(el.name()) + "> is not supported; its text is spoken", beh.id);
    }
    if (beh.prosody.size() > first) open.push_back({el, first, beh.prosody.size()});
    return SsmlStep::Descend;
  }
  // The walk leaves el after `words` words: the spans it opened end there.
  void leave(pugi::xml_node el, uint32_t words) {
    if (open.empty() || open.back().element != el) return;
    for (size_t i = open.back().first; i < open.back().end; ++i) beh.prosody[i].end_word = words;
    open.pop_back();
  }
};

enum class Collected : uint8_t { Ok, Failed, WhitespaceDropped };

// Walks container's subtree in document order (no recursion), taking text and markers.
// Nested <description> elements and the content of markers are skipped.
// In a tree without white-space-only text (XmlSource::whitespaceTextDropped), such a node
// matters only where it would separate two words: between text that ends in a word and text
// that starts with one. There, when the source between them may hold one, the walk stops
// with WhitespaceDropped (readSpeechContent then reads the tree that has them).
// ssml: the walk's SSML state when container is an SSML description, else null (<text>: its
// elements other than markers are read for their text only).
Collected collect(BmlContext& ctx, pugi::xml_node container, Behavior& beh, TextCollector& tc, SsmlWalk* ssml) {
  tc.reserve(ctx.src.sourceSpan(container));
  const bool dropped = ctx.src.whitespaceTextDropped() && ctx.src.offsetOf(container.name()) != std::string_view::npos;
  size_t text_end = 0;  // where the last text that added a character ends, in the source
  pugi::xml_node n = container.first_child();
  while (n) {
    bool descend = false;
    const pugi::xml_node_type type = n.type();
    if (type == pugi::node_pcdata || type == pugi::node_cdata) {
      const std::string_view piece = n.value();
      if (dropped && !piece.empty()) {
        const size_t start = ctx.src.offsetOf(piece.data());
        if (tc.in_word && !isXmlSpace(piece[0]) && ctx.src.mayHoldWhitespaceText(text_end, start))
          return Collected::WhitespaceDropped;
        text_end = start + piece.size();
      }
      tc.add(piece);
    } else if (type == pugi::node_element) {
      const char* const qname = n.name();
      const std::string_view local = localName(qname);
      const bool is_mark = sameName(local, "mark"), is_tm = sameName(local, "tm");
      if (is_tm)
        ctx.rewrite(Rewrite::TmMarkers, ctx.src.posOfElement(n, qname), "<tm id> markers read as <sync id> (time= is seconds after the speech start)");
      if (is_mark && container.name() != std::string_view("speak") && localName(container.name()) != "speak")
        ctx.rewrite(Rewrite::SsmlMark, ctx.src.posOfElement(n, qname), "<mark name> markers read as <sync id> (a leading \"speechId:\" is stripped)");
      if (isMarker(local)) {
        // The first id= (name= on <mark>) and the first time=, in one pass. Their values (and
        // the time's name, for its position), not handles: a null handle is a call to make.
        const char* id_value = nullptr;
        const char* time_value = nullptr;
        const char* time_name = nullptr;
        const std::string_view id_name = is_mark ? "name" : "id";
        for (pugi::xml_attribute a = n.first_attribute();; a = a.next_attribute()) {
          const char* const aname = a.name();
          if (*aname == 0) break;  // past the last attribute (a null handle's name is "")
          const std::string_view name = shortString(aname);
          if (!id_value && sameName(name, id_name)) {
            id_value = a.value();
          } else if (!time_value && sameName(name, "time")) {
            time_value = a.value();
            time_name = aname;
          }
        }
        const std::string_view raw = id_value ? shortString(id_value) : "";  // lives as long as the source
        std::string scratch;
        std::string_view id = normalisedView(raw, scratch);
        // raw itself (already normal, nearly always), so its end: no compare needed below.
        const bool id_is_view = !id.empty() && id.data() == raw.data();
        if (is_mark) {
          size_t colon = id.rfind(':');
          if (colon != std::string_view::npos) id = id.substr(colon + 1);
        }
        if (id.empty()) {
          ctx.note("MARKER_WITHOUT_ID", ctx.src.posOfElement(n, qname), "speech marker <" + std::string(local) + "> has no id; ignored", beh.id);
        } else if (!(id_is_view || raw.ends_with(id) ? tc.marker_ids.insert(raw.substr(raw.size() - id.size()))
                                                      : tc.marker_ids.insertCopy(id))) {
          ctx.note("DUPLICATE_MARKER", ctx.src.posOfElement(n, qname), "speech marker \"" + std::string(id) + "\" appears twice; the first one counts", beh.id);
        } else {
          // A speech with markers usually has several: start with room for a few, not one.
          if (beh.markers.empty()) beh.markers.reserve(4);
          SpeechMarker& m = beh.markers.emplace_back();
          setText(m.id, id);
          m.word_index = tc.words;
          m.pos = ctx.src.posOfElement(n, qname);
          if (time_value) {
            std::optional<double> v = parseNumber(time_value);
            if (!v || *v < 0 || *v > 1.0e6) {
              ctx.error(BmlWarning::PARSING_FAILURE, ctx.src.posOfName(time_name, n),
                        "marker time=\"" + normaliseSpace(time_value) + "\" is not a time in seconds; behaviour dropped", beh.id);
              beh.markers.pop_back();
              return Collected::Failed;
            }
            m.time_s = *v;
          }
        }
      } else if (ssml) {
        descend = ssml->enter(n, local, tc) == SsmlStep::Descend;
      } else if (!sameName(local, "description")) {
        descend = true;  // Greta pitchaccent/boundary, MaryXML phrases: their text counts
      }
    }
    if (descend) {
      if (const pugi::xml_node child = n.first_child(); child) {
        n = child;
        continue;
      }
    }
    // Next in document order below container: a sibling, else an ancestor's sibling.
    for (;;) {
      if (ssml) ssml->leave(n, tc.words);
      if (const pugi::xml_node next = n.next_sibling(); next) {
        n = next;
        break;
      }
      n = n.parent();
      if (!n || n == container) return Collected::Ok;
    }
  }
  return Collected::Ok;
}

// collect, again over the tree with white-space-only text when the first walk asks for it,
// as if that walk had not been made (its diagnostics and markers undone).
// ssml: read container as an SSML description (prosody spans into beh.prosody).
bool collectText(BmlContext& ctx, pugi::xml_node container, Behavior& beh, TextCollector& tc, bool ssml = false) {
  const size_t diagnostics = ctx.out.size();
  const auto reported = ctx.reported;
  SsmlWalk walk{ctx, beh, {}};
  Collected result = collect(ctx, container, beh, tc, ssml ? &walk : nullptr);
  if (result == Collected::WhitespaceDropped) {
    auto& items = ctx.out.items();
    items.erase(items.begin() + static_cast<ptrdiff_t>(diagnostics), items.end());
    ctx.reported = reported;
    beh.markers.clear();
    beh.prosody.clear();
    tc = TextCollector{};
    walk.open.clear();
    result = collect(ctx, ctx.src.withWhitespaceText(container), beh, tc, ssml ? &walk : nullptr);
  }
  // A span over no words changes nothing (a break has no words: it sits before one).
  std::erase_if(beh.prosody, [](const ProsodySpan& p) { return p.kind != "break" && p.first_word >= p.end_word; });
  return result == Collected::Ok;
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
    if (sameName(local, "text")) {
      if (!out.text) out.text = c;
      continue;
    }
    if (!sameName(local, "description")) continue;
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

void checkAudio(BmlContext& ctx, pugi::xml_node el, const AttributeEntry* ref, Behavior& beh) {
  if (!ref) return;
  beh.audio_ref = normaliseSpace(ref->value());
  if (beh.audio_ref.empty()) return;
  std::error_code ec;
  std::filesystem::path path(beh.audio_ref);
  if (path.is_relative() && !ctx.options.base_dir.empty()) path = std::filesystem::path(ctx.options.base_dir) / path;
  if (std::filesystem::is_regular_file(path, ec)) beh.audio_path = path.string();
  else
    ctx.note("AUDIO_NOT_FOUND", ctx.src.posOfName(ref->name_data, el),
             "audio file \"" + beh.audio_ref + "\" not found; the speech is synthesised from its text", beh.id);
}

}  // namespace

bool readSpeechContent(BmlContext& ctx, pugi::xml_node el, const AttributeEntry* ref, Behavior& beh) {
  TextCollector tc;
  const SpeechChildren children = speechChildren(el);
  const pugi::xml_node text_el = children.text;
  if (const pugi::xml_node desc = children.description; desc) {
    pugi::xml_node speak = desc;
    for (pugi::xml_node c = desc.first_child(); c; c = c.next_sibling())
      if (c.type() == pugi::node_element && localName(c.name()) == "speak") speak = c;
    if (!collectText(ctx, speak, beh, tc, true)) return false;
  } else if (text_el) {
    if (!collectText(ctx, text_el, beh, tc)) return false;
  } else if (ctx.legacy()) {
    pugi::xml_attribute text_attr = el.attribute("text");
    if (!collectText(ctx, el, beh, tc)) return false;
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
  checkAudio(ctx, el, ref, beh);
  return true;
}

}  // namespace anima::markup::detail
