// The lower-case MPML reader: MPML 1.0 (Tsutsui 1998), 2.0e (Zong 2000), 3.0 (Prendinger,
// Descamps, Ishizuka, JVLC 15, 2004) and MPML-FLASH (Yang 2004); shared/reference/
// fml-vhml-mpml.md §5.1, §5.4; tests/data/conformance/mpml/EXPECTATIONS.md.
//
// One document is one MERGE block. head holds declarations; body, scene, page, seq and
// `<agent id>` (1.0 nesting) play their children in order, par together. The agent of an
// element is its `agent=` attribute or the nearest enclosing <agent id>. Page variables and
// page scripts (txt, consult, wait target, execute) need a browser: warned and skipped.
#include <algorithm>

#include "markup/detail/mpml_common.h"

namespace anima::markup::detail {
namespace {

class MpmlClassicReader {
 public:
  MpmlClassicReader(const XmlSource& source, const ReadOptions& options, Document& doc, Diagnostics& out)
      : b_(source, options, out), doc_(doc) {}

  void run() {
    pugi::xml_node root = b_.src.root();
    block_.id = "mpml" + std::to_string(b_.opt.document_index + 1);
    block_.id_generated = true;
    block_.pos = b_.at(root);
    Frontier cur{blockStartRef(0.0)};
    for (pugi::xml_node c : root.children()) {
      if (c.type() != pugi::node_element) continue;
      std::string_view name = localName(c.name());
      if (name == "head") continue;  // declarations only
      MpmlPlayed r = playItem(c, cur, "");
      if (r.any) cur = r.end;
    }
    doc_.blocks.push_back(std::move(block_));
  }

 private:
  std::string agentOf(pugi::xml_node el, const std::string& inherited) const {
    std::string a = normaliseSpace(el.attribute("agent").value());
    return a.empty() ? inherited : a;
  }

  MpmlPlayed playChildren(pugi::xml_node node, bool sequential, const Frontier& base, const std::string& agent) {
    MpmlPlayed acc{base, false};
    Frontier ends;
    for (pugi::xml_node c : node.children()) {
      if (c.type() != pugi::node_element) continue;
      MpmlPlayed r = playItem(c, sequential ? acc.end : base, agent);
      if (!r.any) continue;
      if (sequential) acc.end = r.end;
      else mergeInto(ends, r.end);
      acc.any = true;
    }
    if (!sequential && acc.any) acc.end = joined(ends, b_.joinId(), b_.at(node), block_);
    return acc;
  }

  void unsupported(pugi::xml_node el, const std::string& what) {
    b_.warn(BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED, "", b_.at(el), what, block_.id);
  }

  MpmlPlayed playItem(pugi::xml_node el, const Frontier& base, const std::string& inherited) {
    std::string_view name = localName(el.name());
    std::string agent = agentOf(el, inherited);
    MpmlPlayed none{base, false};
    if (name == "body" || name == "scene" || name == "page" || name == "seq") return playChildren(el, true, base, agent);
    if (name == "par") return playChildren(el, false, base, agent);
    if (name == "agent") {
      std::string id = normaliseSpace(el.attribute("id").value());
      if (id.empty()) id = normaliseSpace(el.attribute("name").value());
      return playChildren(el, true, base, id.empty() ? agent : id);
    }
    if (name == "speak") return speak(el, base, agent);
    if (name == "act" || name == "play") {
      std::string lexeme = toUpper(normaliseSpace(el.attribute("act").value()));
      if (lexeme.empty()) lexeme = toUpper(normaliseSpace(el.attribute("name").value()));
      if (lexeme.empty()) {
        b_.warn(BmlWarning::CANNOT_CREATE_BEHAVIOR, "", b_.at(el), "<" + std::string(name) + "> has no act=\"NAME\"; dropped", block_.id);
        return none;
      }
      Behavior b;
      if (!b_.make(b, BehaviorType::Gesture, el, agent)) return none;
      b.lexeme = lexeme;
      return b_.place(std::move(b), base, block_);
    }
    if (name == "move") return move(el, base, agent);
    if (name == "emotion") return emotion(el, base, agent);
    if (name == "think") {
      unsupported(el, "<think> (a thought balloon) is not supported; its text is not spoken");
      return none;
    }
    if (name == "consult" || name == "switch") {
      b_.warn(BmlWarning::None, "PAGE_VARIABLE_UNKNOWN", b_.at(el),
              "<" + std::string(name) + ">: page variable '" + el.attribute("target").value() +
                  "' is unknown in this run, so no <test> is played");
      return none;
    }
    if (name == "execute") {
      unsupported(el, "<execute> (page script) is not supported; skipped");
      return none;
    }
    if (name == "wait" || name == "pause") {
      if (pugi::xml_attribute target = el.attribute("target")) {
        b_.warn(BmlWarning::None, "PAGE_VARIABLE_UNKNOWN", b_.at(el),
                "<" + std::string(name) + ">: page variable '" + target.value() + "' cannot be set in this run; skipped");
        return none;
      }
      pugi::xml_attribute t = el.attribute("time");
      if (!t) t = el.attribute("duration");
      if (!t) t = el.attribute("length");
      if (!t) t = el.attribute("dur");
      std::optional<double> s = b_.seconds(el, t);
      if (!s) {
        if (!t) b_.warn(BmlWarning::None, "MISSING_ATTRIBUTE", b_.at(el), "<" + std::string(name) + "> has no time; skipped");
        return none;
      }
      return {shifted(base, *s), true};
    }
    if (name == "ref" || name == "listen" || name == "txt" || name == "a" || name == "anchor") {
      unsupported(el, "<" + std::string(name) + "> is not supported; skipped");
      return none;
    }
    b_.warn(BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED, "", b_.at(el),
            "unknown MPML element <" + std::string(el.name()) + ">; skipped", block_.id);
    return none;
  }

  MpmlPlayed speak(pugi::xml_node el, const Frontier& base, const std::string& agent) {
    std::string text;
    for (pugi::xml_node c : el.children()) {
      if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) {
        text += c.value();
      } else if (c.type() == pugi::node_element && localName(c.name()) == "txt") {
        b_.warn(BmlWarning::None, "PAGE_VARIABLE_UNKNOWN", b_.at(c),
                "<txt>: page variable '" + std::string(c.attribute("target").value()) + "' is unknown, so nothing is inserted");
      } else if (c.type() == pugi::node_element) {
        b_.warn(BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED, "", b_.at(c),
                "<" + std::string(c.name()) + "> inside <speak> is not supported; its text is spoken", block_.id);
        text += ' ';
        text += c.child_value();
      }
      text += ' ';
    }
    Behavior b;
    std::string normal = normaliseSpace(text);
    if (normal.empty()) {
      b_.warn(BmlWarning::CANNOT_CREATE_BEHAVIOR, "", b_.at(el), "<speak> has no text; dropped", block_.id);
      return {base, false};
    }
    if (!b_.make(b, BehaviorType::Speech, el, agent)) return {base, false};
    b.text = std::move(normal);
    return b_.place(std::move(b), base, block_);
  }

  MpmlPlayed move(pugi::xml_node el, const Frontier& base, const std::string& agent) {
    Behavior b;
    std::string spot = normaliseSpace(el.attribute("spot").value());
    std::optional<double> x = parseNumber(el.attribute("x").value());
    std::optional<double> y = parseNumber(el.attribute("y").value());
    if (spot.empty() && !(x && y)) {
      b_.warn(BmlWarning::CANNOT_CREATE_BEHAVIOR, "", b_.at(el), "<move> needs spot=\"S\" or numeric x= and y=; dropped", block_.id);
      return {base, false};
    }
    if (!b_.make(b, BehaviorType::Locomotion, el, agent)) return {base, false};
    if (!spot.empty()) {
      b.params.push_back({"target", spot, 0.0, false});
    } else {
      b.params.push_back({"x", std::to_string(*x), *x, true});
      b.params.push_back({"y", std::to_string(*y), *y, true});
    }
    return b_.place(std::move(b), base, block_);
  }

  // faceShift that takes no time in its container: the time base after it is unchanged.
  MpmlPlayed emotion(pugi::xml_node el, const Frontier& base, const std::string& agent) {
    std::string type = toUpper(normaliseSpace(el.attribute("type").value()));
    if (type.empty()) {
      b_.warn(BmlWarning::CANNOT_CREATE_BEHAVIOR, "", b_.at(el), "<emotion> has no type; dropped", block_.id);
      return {base, false};
    }
    double amount = 0.5;
    if (pugi::xml_attribute i = el.attribute("intensity")) {
      std::optional<double> v = parseNumber(i.value());
      if (!v) {
        b_.warn(BmlWarning::None, "INVALID_VALUE", b_.at(el, i), "intensity=\"" + std::string(i.value()) + "\" is not a number 0..5; 2.5 used");
      } else {
        if (*v < 0 || *v > 5)
          b_.warn(BmlWarning::None, "VALUE_CLAMPED", b_.at(el, i), "intensity=\"" + std::string(i.value()) + "\" is outside 0..5; clamped");
        amount = std::clamp(*v, 0.0, 5.0) / 5.0;
      }
    }
    Behavior b;
    if (!b_.make(b, BehaviorType::FaceShift, el, agent)) return {base, false};
    b.lexeme = type;
    b.params.push_back({"amount", std::to_string(amount), amount, true});
    b_.place(std::move(b), base, block_);
    return {base, false};
  }

  MpmlBuilder b_;
  Document& doc_;
  Block block_;
};

}  // namespace

void readMpmlClassic(const XmlSource& source, const ReadOptions& options, Document& out_doc, Diagnostics& out) {
  MpmlClassicReader(source, options, out_doc, out).run();
}

}  // namespace anima::markup::detail
