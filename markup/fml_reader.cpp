// The iFACE FML 2.1 reader (Arya & DiPaola, "Multispace behavioral model for face-based affective
// social agents", IEEE Trans. Multimedia 9(6), 2007; shared/reference/fml-vhml-mpml.md §2; the
// reading rules of tests/data/conformance/fml/EXPECTATIONS.md).
//
// One document is one MERGE block. The story is a tree of time containers (story, act/action and
// seq: in order; par: together; excl: the child chosen by an event) whose leaves are moves
// (talk, expr, hdmv, fap). Times are milliseconds from the move's time base (fml_timebase.h).
//
// Events: `--event NAME=VALUE@T` values reach the reader through ReadOptions::events. A choice
// or a loop check is made with the value in effect at the point's *estimated* block time (the
// sum of explicit begin/end times, talk at kEstimatedWord_s per word); an event at or before the
// submission time is simply the current value. When no branch matches but a later event sets a
// matching value, the excl waits for it: the chosen child starts no earlier than that event.
#include <algorithm>
#include <set>
#include <string>
#include <tuple>

#include "markup/detail/fml_faps.h"
#include "markup/detail/fml_timebase.h"
#include "markup/detail/readers.h"
#include "markup/vocabulary.h"

namespace anima::markup::detail {
namespace {

constexpr long kMaxRepeat = 1000;
constexpr size_t kMaxBehaviors = 20000;
constexpr double kEstimatedWord_s = 0.35;  // reader-side estimate, only for choosing event branches
constexpr double kEstimatedMove_s = 1.0;

enum class Kind { Seq, Par };

struct Played {
  Frontier end;            // where the next item of a seq starts
  double est_end_s = 0.0;  // estimated block-relative time of that point
  bool any = false;        // something was played
};

pugi::xml_attribute firstAttr(pugi::xml_node node, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (pugi::xml_attribute a = node.attribute(n)) return a;
  return {};
}

void gatherText(pugi::xml_node node, std::string& out) {
  for (pugi::xml_node c : node.children()) {
    if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) {
      out += c.value();
      out += ' ';
    } else if (c.type() == pugi::node_element) {
      gatherText(c, out);
    }
  }
}

size_t countWords(std::string_view text) {
  size_t n = 0;
  bool in_word = false;
  for (char c : text) {
    bool space = c == ' ';
    if (!space && !in_word) ++n;
    in_word = !space;
  }
  return n;
}

class FmlReader {
 public:
  FmlReader(const XmlSource& source, const ReadOptions& options, Document& doc, Diagnostics& out)
      : src_(source), opt_(options), doc_(doc), out_(out) {}

  void run() {
    pugi::xml_node root = src_.root();
    block_.id = "fml" + std::to_string(opt_.document_index + 1);
    block_.id_generated = true;
    block_.pos = src_.pos(root);
    for (pugi::xml_node c : root.children())
      if (c.type() == pugi::node_element && localName(c.name()) == "model") readModel(c);
    Frontier cur{blockStartRef(0.0)};
    double est = 0.0;
    for (pugi::xml_node c : root.children()) {
      if (c.type() != pugi::node_element || localName(c.name()) == "model") continue;
      Played r = playItem(c, cur, est, Kind::Seq);
      cur = r.end;
      est = r.est_end_s;
    }
    doc_.blocks.push_back(std::move(block_));
  }

 private:
  // ---- diagnostics (each position and code once, since loops revisit elements) ----
  void report(Severity sev, BmlWarning type, std::string code, SourcePos pos, std::string msg) {
    if (code.empty()) code = std::string(bmlWarningName(type));
    if (!reported_.insert({pos.line, pos.column, code}).second) return;
    out_.report(sev, type, std::move(code), opt_.file, pos, std::move(msg),
                type == BmlWarning::None ? std::string() : block_.id);
  }
  void warn(BmlWarning type, std::string code, SourcePos pos, std::string msg) {
    report(Severity::Warning, type, std::move(code), pos, std::move(msg));
  }
  SourcePos at(pugi::xml_node n) const { return src_.pos(n); }
  SourcePos at(pugi::xml_node n, pugi::xml_attribute a) const { return src_.pos(n, a); }

  // ---- model ----
  void readModel(pugi::xml_node model) {
    for (pugi::xml_node c : model.children()) {
      if (c.type() != pugi::node_element) continue;
      std::string_view name = localName(c.name());
      if (name == "event") {
        std::string ev = normaliseSpace(firstAttr(c, {"name", "id"}).value());
        if (ev.empty()) {
          warn(BmlWarning::None, "MISSING_ATTRIBUTE", at(c), "<event> has no name; ignored");
          continue;
        }
        if (findEvent(ev)) continue;
        doc_.events.push_back({ev, firstAttr(c, {"value", "val"}).value(), at(c)});
      } else if (name == "template") {
        std::string t = normaliseSpace(c.attribute("name").value());
        if (t.empty()) {
          warn(BmlWarning::None, "MISSING_ATTRIBUTE", at(c), "<template> has no name; ignored");
          continue;
        }
        if (std::none_of(templates_.begin(), templates_.end(), [&](auto& p) { return p.first == t; }))
          templates_.emplace_back(t, c);
      } else if (name != "param") {
        warn(BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED, "", at(c),
             "unknown FML element <" + std::string(c.name()) + "> in <model>; skipped");
      }
    }
  }

  const EventDecl* findEvent(const std::string& name) const {
    for (const auto& e : doc_.events)
      if (e.name == name) return &e;
    return nullptr;
  }

  void ensureDeclared(const std::string& name, SourcePos pos) {
    if (findEvent(name)) return;
    warn(BmlWarning::None, "EVENT_UNDECLARED", pos,
         "event '" + name + "' is not declared in <model>; its value is taken as \"\"");
    doc_.events.push_back({name, "", pos});
  }

  // Value of event `name` at block-relative time t_s.
  std::string valueAt(const std::string& name, double t_s) const {
    const EventDecl* decl = findEvent(name);
    std::string value = decl ? decl->value : std::string();
    double best = -1e300;
    for (const auto& e : opt_.events) {
      double rel = e.time_s - opt_.submitted_s;
      if (e.name == name && rel <= t_s + 1e-9 && rel >= best) {
        best = rel;
        value = e.value;
      }
    }
    return value;
  }

  // Earliest block-relative time after t_s at which an outside event sets `name` to a value
  // accepted by `accepts`; negative when none.
  template <typename Pred>
  double nextEventTime(const std::string& name, double t_s, Pred accepts) const {
    double best = -1.0;
    for (const auto& e : opt_.events) {
      double rel = e.time_s - opt_.submitted_s;
      if (e.name == name && rel > t_s + 1e-9 && accepts(e.value) && (best < 0 || rel < best)) best = rel;
    }
    return best;
  }

  // ---- times ----
  // Reads a millisecond attribute into seconds. false (with an error) when it is not a number.
  bool readMs(pugi::xml_node n, const char* name, double& out_s, bool& present) {
    present = false;
    pugi::xml_attribute a = n.attribute(name);
    if (!a) return true;
    std::optional<double> v = parseNumber(a.value());
    if (!v || std::abs(*v) > 1e9) {
      report(Severity::Error, BmlWarning::PARSING_FAILURE, "", at(n, a),
             std::string(name) + "=\"" + a.value() + "\" is not a number of milliseconds; <" +
                 n.name() + "> dropped");
      return false;
    }
    present = true;
    out_s = *v / 1000.0;
    return true;
  }

  // ---- items ----
  Played nothing(const Frontier& base, double est) { return {base, est, false}; }

  Played playItem(pugi::xml_node node, const Frontier& base, double est, Kind parent) {
    pugi::xml_attribute rep = node.attribute("repeat");
    if (!rep) return playOnce(node, base, est, parent);
    std::string text = normaliseSpace(rep.value());
    if (size_t semi = text.find(';'); semi != std::string::npos)
      return playUntil(node, rep, normaliseSpace(text.substr(0, semi)),
                       normaliseSpace(text.substr(semi + 1)), base, est, parent);
    long count = 1;
    std::optional<long> n = parseInteger(text);
    if (!n || *n < 1) {
      warn(BmlWarning::None, "INVALID_REPEAT", at(node, rep),
           "repeat=\"" + std::string(rep.value()) + "\" is neither a count >= 1 nor EVENT;VALUE; played once");
    } else if (*n > kMaxRepeat) {
      warn(BmlWarning::None, "VALUE_CLAMPED", at(node, rep),
           "repeat=\"" + text + "\" is more than " + std::to_string(kMaxRepeat) + "; clamped");
      count = kMaxRepeat;
    } else {
      count = *n;
    }
    Played acc = nothing(base, est);
    for (long i = 0; i < count; ++i) {
      Played r = playOnce(node, acc.end, acc.est_end_s, parent);
      if (!r.any) break;  // an empty iteration stays empty
      acc = {r.end, r.est_end_s, true};
    }
    return acc;
  }

  // repeat="E;V": play, then stop once E == V; at least once; bounded.
  Played playUntil(pugi::xml_node node, pugi::xml_attribute rep, const std::string& ev,
                   const std::string& want, const Frontier& base, double est, Kind parent) {
    if (ev.empty()) {
      warn(BmlWarning::None, "INVALID_REPEAT", at(node, rep), "repeat has no event name; played once");
      return playOnce(node, base, est, parent);
    }
    ensureDeclared(ev, at(node, rep));
    Played acc = nothing(base, est);
    for (long i = 0; i < kMaxRepeat; ++i) {
      Played r = playOnce(node, acc.end, acc.est_end_s, parent);
      bool progressed = r.any && r.est_end_s > acc.est_end_s;
      if (r.any) acc = {r.end, r.est_end_s, true};
      if (valueAt(ev, acc.est_end_s) == want) return acc;
      double t = nextEventTime(ev, acc.est_end_s, [&](const std::string& v) { return v == want; });
      if (t < 0) {
        warn(BmlWarning::None, "LOOP_NEEDS_EVENT", at(node, rep),
             "the loop ends only when event '" + ev + "' becomes \"" + want +
                 "\", which no --event sets; played once");
        return acc;
      }
      if (!progressed) {  // a loop of empty iterations spins until the event arrives
        mergeInto(acc.end, Frontier{blockStartRef(t)});
        acc.est_end_s = t;
        return acc;
      }
    }
    warn(BmlWarning::None, "LOOP_BOUNDED", at(node, rep),
         "the loop was cut after " + std::to_string(kMaxRepeat) + " iterations");
    return acc;
  }

  Played playOnce(pugi::xml_node node, const Frontier& base, double est, Kind parent) {
    std::string_view name = localName(node.name());
    if (name == "talk" || name == "expr" || name == "hdmv" || name == "fap") return playMove(node, name, base, est);
    bool seq = name == "seq" || name == "act" || name == "action" || name == "story";
    bool par = name == "par";
    bool excl = name == "excl";
    bool tmpl = name == "behavior";
    if (!seq && !par && !excl && !tmpl) {
      warn(BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED, "", at(node),
           "unknown FML element <" + std::string(node.name()) + ">; skipped with its content");
      return nothing(base, est);
    }
    double begin_s = 0.0;
    bool has_begin = false;
    if (!readMs(node, "begin", begin_s, has_begin)) return nothing(base, est);
    Frontier start = shifted(base, begin_s);
    double est_start = est + begin_s;
    Played r;
    if (excl) r = playExcl(node, start, est_start);
    else if (tmpl) r = playTemplate(node, start, est_start, parent == Kind::Par ? Kind::Par : Kind::Seq);
    else r = playChildren(node, par ? Kind::Par : Kind::Seq, start, est_start);
    if (!r.any) return nothing(base, est);
    return r;
  }

  Played playChildren(pugi::xml_node node, Kind kind, const Frontier& base, double est) {
    if (kind == Kind::Seq) {
      Played acc = nothing(base, est);
      for (pugi::xml_node c : node.children()) {
        if (c.type() != pugi::node_element) continue;
        Played r = playItem(c, acc.end, acc.est_end_s, Kind::Seq);
        if (r.any) acc = {r.end, r.est_end_s, true};
      }
      return acc;
    }
    Played acc = nothing({}, est);
    for (pugi::xml_node c : node.children()) {
      if (c.type() != pugi::node_element) continue;
      Played r = playItem(c, base, est, Kind::Par);
      if (!r.any) continue;
      mergeInto(acc.end, r.end);
      acc.est_end_s = std::max(acc.est_end_s, r.est_end_s);
      acc.any = true;
    }
    if (!acc.any) return nothing(base, est);
    acc.end = joined(acc.end, "j" + std::to_string(next_join_++), at(node), block_);
    return acc;
  }

  Played playExcl(pugi::xml_node node, const Frontier& base, double est) {
    pugi::xml_attribute ev_attr = firstAttr(node, {"event_name", "ev_name"});
    std::string ev = normaliseSpace(ev_attr.value());
    if (ev.empty()) {
      warn(BmlWarning::None, "MISSING_ATTRIBUTE", at(node), "<excl> has no event_name; it plays nothing");
      return nothing(base, est);
    }
    ensureDeclared(ev, at(node, ev_attr));
    std::vector<std::pair<pugi::xml_node, std::vector<std::string>>> branches;
    for (pugi::xml_node c : node.children()) {
      if (c.type() != pugi::node_element) continue;
      pugi::xml_attribute guard = firstAttr(c, {"event_value", "ev_val"});
      if (!guard) {
        warn(BmlWarning::None, "EXCL_CHILD_UNGUARDED", at(c),
             "<" + std::string(c.name()) + "> in an <excl> has no event_value and can never be played");
        continue;
      }
      std::vector<std::string> alts;
      std::string_view v = guard.value();
      for (size_t b = 0;;) {
        size_t bar = v.find('|', b);
        alts.push_back(normaliseSpace(v.substr(b, bar == std::string_view::npos ? v.npos : bar - b)));
        if (bar == std::string_view::npos) break;
        b = bar + 1;
      }
      branches.emplace_back(c, std::move(alts));
    }
    auto choose = [&](const std::string& value) -> pugi::xml_node {
      for (auto& [child, alts] : branches)
        if (std::find(alts.begin(), alts.end(), value) != alts.end()) return child;
      return {};
    };
    if (pugi::xml_node child = choose(valueAt(ev, est))) return playItem(child, base, est, Kind::Par);
    double t = nextEventTime(ev, est, [&](const std::string& v) { return bool(choose(v)); });
    if (t < 0) return nothing(base, est);
    std::string value;
    for (const auto& e : opt_.events)
      if (e.name == ev && std::abs(e.time_s - opt_.submitted_s - t) < 1e-9 && choose(e.value)) value = e.value;
    Frontier waited = base;
    mergeInto(waited, Frontier{blockStartRef(t)});
    return playItem(choose(value), waited, t, Kind::Par);
  }

  Played playTemplate(pugi::xml_node node, const Frontier& base, double est, Kind kind) {
    pugi::xml_attribute attr = firstAttr(node, {"template", "name"});
    std::string name = normaliseSpace(attr.value());
    auto it = std::find_if(templates_.begin(), templates_.end(), [&](auto& p) { return p.first == name; });
    if (it == templates_.end()) {
      warn(BmlWarning::None, "UNKNOWN_TEMPLATE", at(node, attr),
           "no <template name=\"" + name + "\"> in <model>; nothing is played");
      return nothing(base, est);
    }
    if (std::find(active_templates_.begin(), active_templates_.end(), name) != active_templates_.end()) {
      warn(BmlWarning::None, "TEMPLATE_RECURSION", at(node, attr),
           "template '" + name + "' instantiates itself; the inner instance is skipped");
      return nothing(base, est);
    }
    active_templates_.push_back(name);
    Played r = playChildren(it->second, kind, base, est);
    active_templates_.pop_back();
    return r;
  }

  // ---- moves ----
  Played playMove(pugi::xml_node node, std::string_view name, const Frontier& base, double est) {
    Behavior b;
    b.pos = at(node);
    double natural_s = kEstimatedMove_s;
    if (name == "talk") {
      std::string text;
      gatherText(node, text);
      b.type = BehaviorType::Speech;
      b.text = normaliseSpace(text);
      if (b.text.empty()) {
        warn(BmlWarning::CANNOT_CREATE_BEHAVIOR, "", b.pos, "<talk> has no text; dropped");
        return nothing(base, est);
      }
      natural_s = static_cast<double>(countWords(b.text)) * kEstimatedWord_s;
    } else if (!readMoveValues(node, name, b)) {
      return nothing(base, est);
    }
    double begin_s = 0.0, end_s = 0.0;
    bool has_begin = false, has_end = false;
    if (!readMs(node, "begin", begin_s, has_begin) || !readMs(node, "end", end_s, has_end))
      return nothing(base, est);
    if (has_end && end_s < begin_s) {
      warn(BmlWarning::IMPOSSIBLE_TO_SCHEDULE, "", at(node, node.attribute("end")),
           "end (" + std::string(node.attribute("end").value()) + " ms) is before begin (" +
               std::to_string(static_cast<long>(begin_s * 1000)) + " ms); <" + std::string(name) + "> dropped");
      return nothing(base, est);
    }
    if (block_.behaviors.size() >= kMaxBehaviors) {
      warn(BmlWarning::None, "LIMIT_EXCEEDED", block_.pos,
           "more than " + std::to_string(kMaxBehaviors) + " behaviours; the rest is dropped");
      return nothing(base, est);
    }
    b.id = b.type == BehaviorType::Speech ? "s" + std::to_string(next_speech_++) : "b" + std::to_string(next_behavior_++);
    anchorAt(b, "start", base, begin_s, block_);
    if (has_end) bindOwn(b, "end", "start", end_s - begin_s);
    double est_end = est + (has_end ? end_s : begin_s + natural_s);
    Frontier end{pointRef(b.id, "end")};
    block_.behaviors.push_back(std::move(b));
    return {end, est_end, true};
  }

  static void addParam(Behavior& b, std::string name, std::string text, double number, bool numeric) {
    b.params.push_back({std::move(name), std::move(text), number, numeric});
  }

  // Number attribute (value|val); false with an error when present but not a number.
  bool readValue(pugi::xml_node node, double& out_v, bool& present) {
    pugi::xml_attribute a = firstAttr(node, {"value", "val"});
    present = bool(a);
    if (!a) return true;
    std::optional<double> v = parseNumber(a.value());
    if (!v) {
      report(Severity::Error, BmlWarning::PARSING_FAILURE, "", at(node, a),
             std::string(a.name()) + "=\"" + a.value() + "\" is not a number; <" + node.name() + "> dropped");
      return false;
    }
    out_v = *v;
    return true;
  }

  double clamped(pugi::xml_node node, double v, double limit) {
    if (v >= -limit && v <= limit) return v;
    double c = std::clamp(v, -limit, limit);
    pugi::xml_attribute a = firstAttr(node, {"value", "val"});
    warn(BmlWarning::None, "VALUE_CLAMPED", at(node, a),
         std::string(a.name()) + "=\"" + a.value() + "\" is outside " + std::to_string(static_cast<int>(-limit)) +
             ".." + std::to_string(static_cast<int>(limit)) + "; clamped to " + std::to_string(static_cast<int>(c)));
    return c;
  }

  bool readMoveValues(pugi::xml_node node, std::string_view name, Behavior& b) {
    pugi::xml_attribute type_attr = firstAttr(node, {"type", "dir"});
    std::string type = normaliseSpace(type_attr.value());
    double v = 0.0;
    bool has_v = false;
    if (name == "expr") {
      if (type.empty()) {
        warn(BmlWarning::CANNOT_CREATE_BEHAVIOR, "", b.pos, "<expr> has no type; dropped");
        return false;
      }
      if (!readValue(node, v, has_v)) return false;
      double amount = has_v ? clamped(node, v, 100.0) / 100.0 : 0.5;
      b.type = BehaviorType::FaceLexeme;
      b.lexeme = toUpper(type);
      addParam(b, "amount", std::to_string(amount), amount, true);
      return true;
    }
    if (name == "hdmv") {
      std::string axis;
      if (type == "yaw" || type == "0") axis = "YAW";
      else if (type == "pitch" || type == "1") axis = "PITCH";
      else if (type == "roll" || type == "2") axis = "ROLL";
      if (axis.empty()) {
        warn(BmlWarning::CANNOT_CREATE_BEHAVIOR, "", type_attr ? at(node, type_attr) : b.pos,
             "unknown hdmv type=\"" + type + "\" (expected yaw, pitch or roll); dropped");
        return false;
      }
      if (!readValue(node, v, has_v)) return false;
      double angle = clamped(node, v, 180.0);
      b.type = BehaviorType::HeadDirectionShift;
      addParam(b, "axis", axis, 0.0, false);
      addParam(b, "angle", std::to_string(angle), angle, true);
      return true;
    }
    // fap
    int number = 0;
    if (std::optional<long> n = parseInteger(type)) number = *n >= 1 && *n <= 68 ? static_cast<int>(*n) : 0;
    else number = fapNumber(type);
    if (number == 0) {
      warn(BmlWarning::CANNOT_CREATE_BEHAVIOR, "", type_attr ? at(node, type_attr) : b.pos,
           "unknown MPEG-4 FAP type=\"" + type + "\" (expected 1..68 or a FAP name); dropped");
      return false;
    }
    if (!readValue(node, v, has_v)) return false;
    if (!has_v) {
      warn(BmlWarning::CANNOT_CREATE_BEHAVIOR, "", b.pos, "<fap> has no value; dropped");
      return false;
    }
    b.type = BehaviorType::Face;
    addParam(b, "fap", std::string(kFapNames[static_cast<size_t>(number - 1)]), number, true);
    addParam(b, "value", std::to_string(v), v, true);
    return true;
  }

  const XmlSource& src_;
  const ReadOptions& opt_;
  Document& doc_;
  Diagnostics& out_;
  Block block_;
  std::vector<std::pair<std::string, pugi::xml_node>> templates_;
  std::vector<std::string> active_templates_;
  std::set<std::tuple<uint32_t, uint32_t, std::string>> reported_;
  int next_speech_ = 1, next_behavior_ = 1, next_join_ = 1;
};

}  // namespace

void readFml(const XmlSource& source, const ReadOptions& options, Document& out_doc, Diagnostics& out) {
  FmlReader(source, options, out_doc, out).run();
}

}  // namespace anima::markup::detail
