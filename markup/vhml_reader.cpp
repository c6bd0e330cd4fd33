// The VHML reader (Virtual Human Markup Language, Working Draft 2001, Marriott et al.;
// shared/reference/fml-vhml-mpml.md §4; the reading rules of
// tests/data/conformance/vhml/EXPECTATIONS.md).
//
// Mixed content: all character data is speech, cut into consecutive parts at every pause,
// break and element with `wait`; persons (and runs outside persons) follow each other. Inline
// tags become behaviours anchored to speech markers at their word position, so their timing
// follows the speech. Positions are Anchors (part, word index, offset) while reading and are
// resolved to SyncRefs once every part's words are known: word 0 is the part's start, the word
// count its end, anything between a generated marker "w<index>" (vhml_resolve.cpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "markup/detail/fml_timebase.h"
#include "markup/detail/readers.h"
#include "markup/detail/vhml_parts.h"
#include "markup/detail/vhml_tables.h"

namespace anima::markup::detail {
namespace {

constexpr size_t kMaxBehaviors = 20000;
constexpr long kMaxRepeat = 100;
struct Speaker {
  std::string character;
  SourcePos pos;
  bool in_person = false;
  std::vector<Param> voice;
  std::string disposition;  // lexeme
};

struct Frame {
  std::string lexeme;  // empty: no emotion
  double amount = 0.5;
  SourcePos pos;
};

struct Segment {
  bool open = false;
  Frame frame;
  size_t start_word = 0;  // global word index where it began
};

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

bool hasWords(pugi::xml_node node) {
  for (pugi::xml_node c : node.children()) {
    if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) {
      for (const char* p = c.value(); *p; ++p)
        if (!isSpace(*p)) return true;
    } else if (c.type() == pugi::node_element && hasWords(c)) {
      return true;
    }
  }
  return false;
}

class VhmlReader {
 public:
  VhmlReader(const XmlSource& source, const ReadOptions& options, Document& doc, Diagnostics& out)
      : src_(source), opt_(options), doc_(doc), out_(out) {}

  void run() {
    block_.id = "vhml" + std::to_string(opt_.document_index + 1);
    block_.id_generated = true;
    block_.pos = src_.pos(src_.root());
    v_.parts.emplace_back();
    walk(src_.root());
    closeSegment();
    for (const auto& m : buildVhmlBlock(v_, block_))
      warn(BmlWarning::None, "MARK_OUTSIDE_SPEECH", m.pos, "<mark name=\"" + m.id + "\"> is not inside any speech; ignored");
    doc_.blocks.push_back(std::move(block_));
  }

 private:
  // ---- diagnostics ----
  void warn(BmlWarning type, std::string code, SourcePos pos, std::string msg) {
    out_.report(Severity::Warning, type, std::move(code), opt_.file, pos, std::move(msg),
                type == BmlWarning::None ? std::string() : block_.id);
  }
  SourcePos at(pugi::xml_node n) const { return src_.pos(n); }
  SourcePos at(pugi::xml_node n, pugi::xml_attribute a) const { return src_.pos(n, a); }

  // A time attribute: `ms`/`s` suffix, bare number = ms. kNoTime when absent or unreadable
  // (the latter is an error at the attribute).
  double readTime(pugi::xml_node el, const char* name) {
    pugi::xml_attribute a = el.attribute(name);
    if (!a) return kNoTime;
    std::string_view v = a.value();
    while (!v.empty() && isSpace(v.back())) v.remove_suffix(1);
    double scale = 0.001;
    if (v.size() >= 2 && v.substr(v.size() - 2) == "ms") v.remove_suffix(2);
    else if (!v.empty() && v.back() == 's') { v.remove_suffix(1); scale = 1.0; }
    std::optional<double> n = parseNumber(v);
    if (!n || *n < 0 || *n > 1e9) {
      out_.error(BmlWarning::PARSING_FAILURE, opt_.file, at(el, a),
                 std::string(name) + "=\"" + a.value() + "\" is not a time (a number with ms or s); ignored",
                 block_.id);
      return kNoTime;
    }
    return *n * scale;
  }

  // intensity 0..100 (a number or a percentage) -> amount 0..1; fallback when absent.
  double readAmount(pugi::xml_node el, double fallback) {
    pugi::xml_attribute a = el.attribute("intensity");
    if (!a) return fallback;
    std::string_view v = a.value();
    while (!v.empty() && isSpace(v.back())) v.remove_suffix(1);
    if (!v.empty() && v.back() == '%') v.remove_suffix(1);
    std::optional<double> n = parseNumber(v);
    if (!n) {
      warn(BmlWarning::None, "INVALID_VALUE", at(el, a),
           "intensity=\"" + std::string(a.value()) + "\" is not a number 0..100; using the default");
      return fallback;
    }
    if (*n < 0 || *n > 100) {
      warn(BmlWarning::None, "VALUE_CLAMPED", at(el, a),
           "intensity=\"" + std::string(a.value()) + "\" is outside 0..100; clamped");
      n = std::clamp(*n, 0.0, 100.0);
    }
    return *n / 100.0;
  }

  // ---- positions ----
  Anchor here() const { return {cur_, v_.parts[static_cast<size_t>(cur_)].count, 0.0, {}}; }
  Anchor wordAnchor(size_t global) const { return {word_part_[global].first, word_part_[global].second, 0.0, {}}; }
  Anchor lastWordEnd() const {
    auto [p, w] = word_part_.back();
    return {p, w + 1, 0.0, {}};
  }

  void cut(Anchor next_start) {
    Part p;
    p.start = std::move(next_start);
    p.character = speaker_.character;
    p.voice = speaker_.voice;
    v_.parts.push_back(std::move(p));
    cur_ = static_cast<int>(v_.parts.size()) - 1;
  }

  Anchor addMark(pugi::xml_node el, std::string name) {
    Part& part = v_.parts[static_cast<size_t>(cur_)];
    Anchor a = here();
    for (const auto& m : part.marks)
      if (m.id == name) {
        a.mark = name;
        return a;
      }
    SpeechMarker m;
    m.id = name;
    m.word_index = part.count;
    m.pos = at(el);
    part.marks.push_back(std::move(m));
    a.mark = std::move(name);
    return a;
  }

  // ---- text ----
  void addText(pugi::xml_node text_node) {
    std::string_view v = text_node.value();
    size_t i = 0;
    while (i < v.size()) {
      while (i < v.size() && isSpace(v[i])) ++i;
      if (i >= v.size()) break;
      size_t b = i;
      while (i < v.size() && !isSpace(v[i])) ++i;
      addWord(v.substr(b, i - b), text_node);
    }
  }

  void addWord(std::string_view word, pugi::xml_node text_node) {
    Part& part = v_.parts[static_cast<size_t>(cur_)];
    if (part.count == 0) {
      part.pos = speaker_.in_person ? speaker_.pos : topLevelPos(text_node);
      v_.slots.push_back({true, cur_});
    } else {
      part.text += ' ';
    }
    part.text += word;
    word_part_.emplace_back(cur_, part.count);
    ++part.count;
  }

  SourcePos topLevelPos(pugi::xml_node n) const {
    pugi::xml_node root = src_.root();
    pugi::xml_node top = n.parent();
    while (top && top.parent() && top.parent() != root && top != root) top = top.parent();
    return at(top ? top : root);
  }

  void addProsody(std::string kind, std::string value, size_t first_global, double scale) {
    for (size_t g = first_global; g < word_part_.size();) {
      int p = word_part_[g].first;
      uint32_t first = word_part_[g].second;
      size_t e = g;
      while (e < word_part_.size() && word_part_[e].first == p) ++e;
      ProsodySpan span{first, word_part_[e - 1].second + 1, kind, value, scale};
      v_.parts[static_cast<size_t>(p)].prosody.push_back(std::move(span));
      g = e;
    }
  }

  static double prosodyScale(std::string_view kind, std::string_view value) {
    std::string_view v = value;
    if (!v.empty() && v.back() == '%') {
      v.remove_suffix(1);
      if (std::optional<double> n = parseNumber(v)) return std::max(0.05, 1.0 + *n / 100.0);
      return 1.0;
    }
    double s = smlLevelScale(kind, value);
    return s > 0 ? s : 1.0;
  }

  // ---- walk ----
  void walk(pugi::xml_node node) {
    for (pugi::xml_node c : node.children()) {
      if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) addText(c);
      else if (c.type() == pugi::node_element) element(c);
    }
  }

  void element(pugi::xml_node el) {
    std::string name(localName(el.name()));
    if (name == "person") return person(el);
    if (name == "paragraph" || name == "p" || name == "vhml") return walk(el);
    if (name == "mark") {
      std::string id = normaliseSpace(el.attribute("name").value());
      if (id.empty()) warn(BmlWarning::None, "MISSING_ATTRIBUTE", at(el), "<mark> has no name; ignored");
      else addMark(el, id);
      return;
    }
    if (name == "pause" || name == "break") return pause(el);
    if (name == "emph" || (name == "emphasis" && isSpeechEmphasis(el))) {
      size_t first = word_part_.size();
      walk(el);
      std::string level = el.attribute("level") ? el.attribute("level").value() : "moderate";
      addProsody("emphasis", level, first, 1.0);
      if (el.attribute("affect")) addProsody("affect", el.attribute("affect").value(), first, 1.0);
      return;
    }
    if (name == "emphasis") return action(el, nullptr);
    if (isVhmlEmotion(name) || name == "default-emotion") return emotion(el, name);
    if (const VhmlAction* a = findVhmlAction(name)) return action(el, a);
    if (name == "jaw-close") return jawClose();
    if (const SmlProsody* p = findSmlProsody(name)) {
      size_t first = word_part_.size();
      walk(el);
      if (pugi::xml_attribute a = el.attribute(std::string(p->attribute).c_str()))
        addProsody(std::string(p->kind), a.value(), first, prosodyScale(p->kind, a.value()));
      if (!p->attribute2.empty())
        if (pugi::xml_attribute a = el.attribute(std::string(p->attribute2).c_str()))
          addProsody(std::string(p->kind2), a.value(), first, prosodyScale(p->kind2, a.value()));
      return;
    }
    if (name == "embed") {
      warn(BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED, "", at(el),
           "<embed> (" + std::string(el.attribute("type").value()) + " " + el.attribute("src").value() +
               ") is not supported; skipped");
      return;
    }
    if (name == "audio") {
      warn(BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED, "", at(el),
           "<audio src=\"" + std::string(el.attribute("src").value()) + "\"> is not supported; its text is spoken instead");
      return walk(el);
    }
    if (name == "dmml" || name == "aiml" || name == "category") {
      warn(BmlWarning::None, "DMML_NOT_INTERPRETED", at(el),
           "<" + std::string(el.name()) + ">: dialogue rules are not interpreted; only template content is spoken");
      return rules(el);
    }
    warn(BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED, "", at(el),
         "unknown VHML element <" + std::string(el.name()) + ">; ignored, its text is spoken");
    walk(el);
  }

  void rules(pugi::xml_node el) {
    for (pugi::xml_node c : el.children()) {
      if (c.type() != pugi::node_element) continue;
      if (localName(c.name()) == "template") walk(c);
      else rules(c);
    }
  }

  bool isSpeechEmphasis(pugi::xml_node el) const {
    std::string ns = std::string(namespaceOf(el)) + " " + std::string(prefixOf(el.name()));
    if (ns.find("gml") != std::string::npos || ns.find("GML") != std::string::npos) return false;
    if (ns.find("sml") != std::string::npos || ns.find("SML") != std::string::npos) return true;
    return hasWords(el);
  }

  void person(pugi::xml_node el) {
    closeSegment();
    Speaker saved = speaker_;
    std::vector<Frame> saved_stack = std::move(stack_);
    stack_.clear();
    cut(here());
    speaker_.in_person = true;
    speaker_.pos = at(el);
    speaker_.character = normaliseSpace(el.attribute("name").value());
    speaker_.voice.clear();
    for (const char* attr : {"gender", "age", "category", "variant", "xml:lang"})
      if (pugi::xml_attribute a = el.attribute(attr))
        speaker_.voice.push_back({attr[0] == 'x' ? "lang" : attr, a.value(), 0.0, false});
    v_.parts[static_cast<size_t>(cur_)].character = speaker_.character;
    v_.parts[static_cast<size_t>(cur_)].voice = speaker_.voice;
    speaker_.disposition = toUpper(normaliseSpace(el.attribute("disposition").value()));
    if (!speaker_.disposition.empty()) {
      stack_.push_back({speaker_.disposition, 0.5, at(el)});
      activate();
    }
    walk(el);
    closeSegment();
    speaker_ = std::move(saved);
    stack_ = std::move(saved_stack);
    cut(here());
    activate();
  }

  void pause(pugi::xml_node el) {
    double gap = readTime(el, "time");
    if (gap < 0) gap = readTime(el, "duration");
    if (gap < 0) {
      pugi::xml_attribute level = el.attribute("length");
      if (!level) level = el.attribute("size");
      if (!level) level = el.attribute("strength");
      gap = level ? smlGap_s(normaliseSpace(level.value())) : 0.5;
      if (gap < 0) {
        warn(BmlWarning::None, "INVALID_VALUE", at(el, level),
             std::string(level.name()) + "=\"" + level.value() + "\" is not a pause length; medium (0.5 s) used");
        gap = 0.5;
      }
    }
    Anchor next = here();
    next.offset_s = gap;
    cut(next);
  }

  // ---- emotions ----
  void activate() {
    closeSegment();
    if (stack_.empty()) return;
    seg_.open = true;
    seg_.frame = stack_.back();
    seg_.start_word = word_part_.size();
  }

  void closeSegment() {
    if (!seg_.open) return;
    seg_.open = false;
    if (seg_.frame.lexeme.empty() || word_part_.size() <= seg_.start_word) return;
    Pending p;
    p.b.type = BehaviorType::FaceLexeme;
    p.b.lexeme = seg_.frame.lexeme;
    p.b.pos = seg_.frame.pos;
    p.b.params.push_back({"amount", std::to_string(seg_.frame.amount), seg_.frame.amount, true});
    p.start = wordAnchor(seg_.start_word);
    p.has_end = true;
    p.end = lastWordEnd();
    addProsody("emotion", seg_.frame.lexeme, seg_.start_word, 1.0);
    emit(std::move(p), &last_emotion_);
  }

  void emotion(pugi::xml_node el, const std::string& name) {
    std::string lexeme = name == "neutral" ? std::string() : name == "default-emotion" ? speaker_.disposition : toUpper(name);
    double duration = readTime(el, "duration");
    bool words = hasWords(el);
    if (!words && duration < 0) {
      warn(BmlWarning::None, "EMPTY_EMOTION", at(el),
           "<" + name + "> has neither text nor duration; no behaviour");
      return;
    }
    double amount = readAmount(el, 0.5);
    if (duration >= 0) {
      closeSegment();
      Anchor start = openAnchor(el);
      if (!lexeme.empty()) {
        Pending p;
        p.b.type = BehaviorType::FaceLexeme;
        p.b.lexeme = lexeme;
        p.b.pos = at(el);
        p.b.params.push_back({"amount", std::to_string(amount), amount, true});
        p.start = start;
        p.duration_s = duration;
        emit(std::move(p), &last_emotion_);
      }
      stack_.push_back({"", amount, at(el)});
      activate();
      walk(el);
      closeSegment();
      stack_.pop_back();
      activate();
      return;
    }
    openAnchor(el);  // only for mark= and wait=; the span starts at its first word
    stack_.push_back({lexeme, amount, at(el)});
    activate();
    walk(el);
    closeSegment();
    stack_.pop_back();
    activate();
  }

  // The point where an element starts when it does not start at its first word: here, or its
  // `mark=` marker; an element with `wait` holds the speech after it.
  Anchor openAnchor(pugi::xml_node el) {
    Anchor a = here();
    std::string mark = normaliseSpace(el.attribute("mark").value());
    if (!mark.empty()) a = addMark(el, mark);
    double wait = readTime(el, "wait");
    if (wait >= 0) {
      Anchor next = here();
      next.offset_s = wait;
      cut(next);
    }
    return a;
  }

  // ---- actions ----
  void action(pugi::xml_node el, const VhmlAction* spec) {
    bool has_intensity = bool(el.attribute("intensity"));
    double amount = readAmount(el, 0.5);
    double duration = readTime(el, "duration");
    bool has_mark_or_wait = el.attribute("mark") || el.attribute("wait");
    Anchor open = openAnchor(el);
    size_t first = word_part_.size();
    walk(el);
    bool span = word_part_.size() > first;
    Pending p;
    p.b.pos = at(el);
    p.start = span && !has_mark_or_wait ? wordAnchor(first) : open;
    if (duration >= 0) p.duration_s = duration;
    else if (span) { p.has_end = true; p.end = lastWordEnd(); }
    VhmlChannel channel = VhmlChannel::Gesture;
    if (!spec) {
      p.b.type = BehaviorType::Gesture;
      p.b.lexeme = "BEAT";
    } else {
      channel = spec->channel;
      p.b.type = spec->type;
      p.b.lexeme = std::string(spec->lexeme);
      std::string which = normaliseSpace(el.attribute("which").value());
      if (which == "left" && !spec->left_lexeme.empty()) p.b.lexeme = std::string(spec->left_lexeme);
      if (which == "right" && !spec->right_lexeme.empty()) p.b.lexeme = std::string(spec->right_lexeme);
      if (spec->type == BehaviorType::Gaze) {
        p.b.params.push_back({"influence", std::string(spec->influence), 0.0, false});
        p.b.params.push_back({"offsetDirection", std::string(spec->direction), 0.0, false});
        p.b.params.push_back({"offsetAngle", std::to_string(30.0 * amount), 30.0 * amount, true});
      }
      if (spec->type == BehaviorType::FaceFacs) {
        std::string side = spec->au == 46 ? "RIGHT" : "BOTH";
        if (which == "left") side = "LEFT";
        else if (which == "right") side = "RIGHT";
        else if (which == "both") side = "BOTH";
        p.b.params.push_back({"au", std::to_string(spec->au), static_cast<double>(spec->au), true});
        p.b.params.push_back({"side", side, 0.0, false});
      }
    }
    if (p.b.type != BehaviorType::Gesture || has_intensity)
      p.b.params.push_back({"amount", std::to_string(amount), amount, true});
    long repeat = 1;
    if (pugi::xml_attribute r = el.attribute("repeat")) {
      std::optional<long> n = parseInteger(r.value());
      if (!n || *n < 1) {
        warn(BmlWarning::None, "INVALID_REPEAT", at(el, r), "repeat=\"" + std::string(r.value()) + "\" is not a count >= 1; once");
      } else {
        repeat = std::min(*n, kMaxRepeat);
      }
    }
    std::string* last = channel == VhmlChannel::Gaze   ? &last_gaze_
                        : channel == VhmlChannel::Head ? &last_head_
                        : channel == VhmlChannel::Gesture ? &last_gesture_
                                                          : nullptr;
    if (p.b.type == BehaviorType::Head) {
      if (el.attribute("repeat")) p.b.params.push_back({"repetition", std::to_string(repeat), static_cast<double>(repeat), true});
      emit(std::move(p), last);
      return;
    }
    bool open_mouth = p.b.lexeme == "OPEN_MOUTH";
    std::string prev;
    for (long i = 0; i < repeat; ++i) {
      Pending copy = p;
      if (i > 0) copy.start_after = prev;
      prev = emit(std::move(copy), last);
      if (prev.empty()) break;
    }
    if (open_mouth && !prev.empty()) open_mouth_ = v_.pending.size() - 1;
  }

  void jawClose() {
    if (open_mouth_ == kNone) return;
    Pending& p = v_.pending[open_mouth_];
    if (p.duration_s < 0 && !p.has_end) {
      p.has_end = true;
      p.end = here();
    } else {
      p.has_cap = true;
      p.cap = here();
    }
    open_mouth_ = kNone;
  }

  // Adds a behaviour; returns its id ("" when the limit is reached). `last` is the channel's
  // previous behaviour, which must end no later than this one starts.
  std::string emit(Pending p, std::string* last) {
    if (v_.pending.size() >= kMaxBehaviors) {
      if (!limit_warned_)
        warn(BmlWarning::None, "LIMIT_EXCEEDED", block_.pos,
             "more than " + std::to_string(kMaxBehaviors) + " behaviours; the rest is dropped");
      limit_warned_ = true;
      return {};
    }
    p.b.id = "b" + std::to_string(v_.pending.size() + 1);
    p.b.character = speaker_.character;
    if (last) {
      if (!last->empty()) v_.channel_pairs.emplace_back(*last, p.b.id);
      *last = p.b.id;
    }
    v_.slots.push_back({false, static_cast<int>(v_.pending.size())});
    v_.pending.push_back(std::move(p));
    return v_.pending.back().b.id;
  }

  static constexpr size_t kNone = std::numeric_limits<size_t>::max();

  const XmlSource& src_;
  const ReadOptions& opt_;
  Document& doc_;
  Diagnostics& out_;
  Block block_;
  VhmlParts v_;
  int cur_ = 0;
  std::vector<std::pair<int, uint32_t>> word_part_;  // global word index -> (part, word)
  std::string last_gaze_, last_head_, last_gesture_, last_emotion_;
  size_t open_mouth_ = kNone;
  Speaker speaker_;
  std::vector<Frame> stack_;
  Segment seg_;
  bool limit_warned_ = false;
};

}  // namespace

void readVhml(const XmlSource& source, const ReadOptions& options, Document& out_doc, Diagnostics& out) {
  VhmlReader(source, options, out_doc, out).run();
}

}  // namespace anima::markup::detail
