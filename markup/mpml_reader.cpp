// The MPML readers' entry point and the MPML3D reader (Nischt, Prendinger, André, Ishizuka,
// "MPML3D: a reactive framework for the Multimodal Presentation Markup Language", IVA 2006;
// shared/reference/fml-vhml-mpml.md §5; tests/data/conformance/mpml/EXPECTATIONS.md).
//
// Head/Entities/Entity declare the agents; every started Task is one block. Body@startImmediately
// starts tasks at the document's submission; an outside event named after a Task
// (`--event TASK=any@T`) starts it at T (Block::submit_delay_s). A task started later with a
// higher priority than every block running at its event time pre-empts them (REPLACE); one with
// a lower priority waits for them (APPEND); otherwise they run together (MERGE). The composer
// decides, at submission (Block::compose_by_priority). Task content is a
// Sequential tree of Parallel/Sequential containers and Actions (calls, mpml_call.cpp).
#include <algorithm>
#include <limits>
#include <map>

#include "markup/detail/mpml_call.h"
#include "markup/detail/mpml_common.h"

namespace anima::markup::detail {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

struct Entity {
  std::string name;
  std::string voice;
};

class Mpml3dReader {
 public:
  Mpml3dReader(const XmlSource& source, const ReadOptions& options, Document& doc, Diagnostics& out)
      : b_(source, options, out), doc_(doc) {}

  void run() {
    pugi::xml_node root = b_.src.root();
    pugi::xml_node body;
    for (pugi::xml_node c : root.children()) {
      if (c.type() != pugi::node_element) continue;
      std::string name = lower(localName(c.name()));
      if (name == "head") readHead(c);
      else if (name == "body") body = c;
      else b_.warn(BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED, "", b_.at(c), "unknown MPML3D element <" + std::string(c.name()) + ">; skipped");
    }
    if (body) readBody(body);
  }

 private:
  void readHead(pugi::xml_node head) {
    for (pugi::xml_node c : head.children()) {
      if (c.type() != pugi::node_element) continue;
      if (lower(localName(c.name())) != "entities") continue;
      for (pugi::xml_node e : c.children()) {
        if (e.type() != pugi::node_element || lower(localName(e.name())) != "entity") continue;
        Entity entity;
        entity.name = normaliseSpace(e.attribute("name").value());
        if (entity.name.empty()) {
          b_.warn(BmlWarning::None, "MISSING_ATTRIBUTE", b_.at(e), "<Entity> has no name; ignored");
          continue;
        }
        for (pugi::xml_node p : e.children())
          if (p.type() == pugi::node_element && lower(localName(p.name())) == "property" &&
              std::string_view(p.attribute("name").value()) == "voice")
            entity.voice = normaliseSpace(p.child_value());
        entities_.push_back(std::move(entity));
      }
    }
  }

  const Entity* findEntity(const std::string& name) const {
    for (const auto& e : entities_)
      if (e.name == name) return &e;
    return nullptr;
  }

  void readBody(pugi::xml_node body) {
    std::vector<std::string> immediate;
    pugi::xml_attribute start_attr = body.attribute("startImmediately");
    std::string list = start_attr.value();
    std::replace(list.begin(), list.end(), ',', ' ');
    for (std::string_view rest = list; !rest.empty();) {
      size_t b = rest.find_first_not_of(" \t\r\n");
      if (b == std::string_view::npos) break;
      size_t e = rest.find_first_of(" \t\r\n", b);
      immediate.emplace_back(rest.substr(b, e == std::string_view::npos ? rest.npos : e - b));
      rest = e == std::string_view::npos ? std::string_view() : rest.substr(e);
    }
    struct Started {
      pugi::xml_node task;
      std::string name;
      int priority;
      double delay_s;
    };
    std::vector<Started> started;
    std::vector<std::string> names;
    for (pugi::xml_node t : body.children()) {
      if (t.type() != pugi::node_element) continue;
      if (lower(localName(t.name())) != "task") {
        b_.warn(BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED, "", b_.at(t), "<" + std::string(t.name()) + "> outside a Task; skipped");
        continue;
      }
      std::string name = normaliseSpace(t.attribute("name").value());
      names.push_back(name);
      int priority = 0;
      if (pugi::xml_attribute p = t.attribute("priority")) {
        std::optional<long> n = parseInteger(p.value());
        if (n && *n >= -1000000 && *n <= 1000000) priority = static_cast<int>(*n);
        else b_.warn(BmlWarning::None, "INVALID_VALUE", b_.at(t, p), "priority=\"" + std::string(p.value()) + "\" is not an integer; 0 used");
      }
      double delay = -1.0;
      if (!name.empty() && std::find(immediate.begin(), immediate.end(), name) != immediate.end()) delay = 0.0;
      for (const auto& ev : b_.opt.events)
        if (!name.empty() && ev.name == name) {
          double rel = std::max(0.0, ev.time_s - b_.opt.submitted_s);
          if (delay < 0 || rel < delay) delay = rel;
        }
      if (delay >= 0) started.push_back({t, name, priority, delay});
    }
    for (const auto& n : immediate)
      if (std::find(names.begin(), names.end(), n) == names.end())
        b_.warn(BmlWarning::None, "UNKNOWN_TASK", b_.at(body, start_attr), "startImmediately names no Task '" + n + "'");
    std::stable_sort(started.begin(), started.end(), [](const Started& a, const Started& b) { return a.delay_s < b.delay_s; });
    for (size_t i = 0; i < started.size(); ++i) {
      const Started& s = started[i];
      Block block;
      bool plain = !s.name.empty() && s.name.find(':') == std::string::npos;
      block.id = plain ? s.name : "mpml" + std::to_string(b_.opt.document_index + 1) + "-task" + std::to_string(i + 1);
      block.id_generated = !plain;
      block.pos = b_.at(s.task);
      block.priority = s.priority;
      block.submit_delay_s = s.delay_s;
      // An event-started task meets whatever runs at its event time: the composer compares
      // priorities then.
      block.compose_by_priority = s.delay_s > 0;
      block_id_ = block.id;
      playChildren(s.task, true, Frontier{blockStartRef(0.0)}, block);
      doc_.blocks.push_back(std::move(block));
    }
  }

  MpmlPlayed playChildren(pugi::xml_node node, bool sequential, const Frontier& base, Block& block) {
    MpmlPlayed acc{base, false};
    Frontier ends;
    for (pugi::xml_node c : node.children()) {
      if (c.type() != pugi::node_element) continue;
      MpmlPlayed r = playItem(c, sequential ? acc.end : base, block);
      if (!r.any) continue;
      if (sequential) acc.end = r.end;
      else mergeInto(ends, r.end);
      acc.any = true;
    }
    if (!sequential && acc.any) acc.end = joined(ends, b_.joinId(), b_.at(node), block);
    return acc;
  }

  MpmlPlayed playItem(pugi::xml_node el, const Frontier& base, Block& block) {
    std::string name = lower(localName(el.name()));
    if (name == "sequential" || name == "seq") return playChildren(el, true, base, block);
    if (name == "parallel" || name == "par") return playChildren(el, false, base, block);
    if (name == "action") return playAction(el, base, block);
    b_.warn(BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED, "", b_.at(el),
            "unknown MPML3D element <" + std::string(el.name()) + ">; skipped", block_id_);
    return {base, false};
  }

  MpmlPlayed playAction(pugi::xml_node el, const Frontier& base, Block& block) {
    MpmlPlayed none{base, false};
    std::string text;
    for (pugi::xml_node c : el.children())
      if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) text += c.value();
    if (normaliseSpace(text).empty()) {
      b_.warn(BmlWarning::None, "EMPTY_ACTION", b_.at(el), "empty <Action>; nothing to do");
      return none;
    }
    if (normaliseQuotes(text))
      b_.warn(BmlWarning::None, "TYPOGRAPHIC_QUOTES", b_.at(el), "typographic quotes in <Action> read as \"");
    std::string why;
    std::optional<Call> call = parseCall(text, why);
    if (!call) {
      b_.error(BmlWarning::PARSING_FAILURE, b_.at(el),
               "<Action> \"" + normaliseSpace(text) + "\" is not a call entity.method(args): " + why + "; dropped", block_id_);
      return none;
    }
    const Entity* entity = findEntity(call->target);
    if (!entity) {
      b_.warn(BmlWarning::CANNOT_CREATE_BEHAVIOR, "", b_.at(el),
              "'" + call->target + "' is not a declared Entity; " + call->target + "." + call->method + "() dropped", block_id_);
      return none;
    }
    const MethodSpec* spec = findMpml3dMethod(call->method);
    if (!spec || !spec->supported) {
      b_.warn(BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED, "", b_.at(el),
              std::string(spec ? "method " : "unknown method ") + call->method + "() " +
                  (spec ? "is not supported" : "") + "; dropped", block_id_);
      return none;
    }
    // Arguments against the signature.
    std::string sig = call->target + "." + call->method + "()";
    std::map<std::string_view, const CallArg*> args;
    for (size_t i = 0; i < spec->params.size(); ++i) {
      const MethodParam& p = spec->params[i];
      if (i >= call->args.size()) {
        if (p.required) {
          b_.warn(BmlWarning::CANNOT_CREATE_BEHAVIOR, "", b_.at(el),
                  sig + " needs the argument '" + std::string(p.name) + "'; dropped", block_id_);
          return none;
        }
        continue;
      }
      const CallArg& a = call->args[i];
      bool ok = p.kind == ParamKind::Number ? a.kind == CallArgKind::Number
              : p.kind == ParamKind::Text   ? a.kind == CallArgKind::String
                                            : a.kind != CallArgKind::Number;
      if (ok && p.kind == ParamKind::Number && i > 0 && a.number < 0) ok = false;
      if (!ok) {
        b_.warn(BmlWarning::CANNOT_CREATE_BEHAVIOR, "", b_.at(el),
                sig + ": argument '" + std::string(p.name) + "' = " + a.text + " has the wrong type or range; dropped", block_id_);
        return none;
      }
      args[p.name] = &a;
    }
    if (call->args.size() > spec->params.size())
      b_.warn(BmlWarning::None, "EXTRA_ARGUMENT", b_.at(el),
              sig + " takes " + std::to_string(spec->params.size()) + " arguments; the rest are ignored");
    auto number = [&](std::string_view n, double fallback) { return args.count(n) ? args[n]->number : fallback; };
    auto has = [&](std::string_view n) { return args.count(n) > 0; };

    Behavior b;
    if (!b_.make(b, spec->type, el, call->target)) return none;
    auto param = [&](std::string name, std::string text_value, double v, bool numeric) {
      b.params.push_back({std::move(name), std::move(text_value), v, numeric});
    };
    switch (spec->type) {
      case BehaviorType::Speech:
        b.text = normaliseSpace(args["text"]->text);
        if (!entity->voice.empty()) param("voice", entity->voice, 0.0, false);
        break;
      case BehaviorType::Gesture:
        b.lexeme = toUpper(args["name"]->text);
        if (has("prep")) {
          bindOwn(b, "strokeStart", "start", number("prep", 0));
          if (has("stroke")) bindOwn(b, "strokeEnd", "strokeStart", number("stroke", 0));
        }
        break;
      case BehaviorType::Head:
        if (spec->lexeme.empty()) {
          double angle = number("angle", 0);
          b.lexeme = angle < 0 ? "TURN_RIGHT" : "TURN_LEFT";
          param("angle", std::to_string(std::abs(angle)), std::abs(angle), true);
          if (has("attack")) {
            double ready = number("attack", 0);
            bindOwn(b, "ready", "start", ready);
            bindOwn(b, "strokeStart", "start", ready);
            if (has("hold")) {
              double relax = ready + number("hold", 0);
              bindOwn(b, "strokeEnd", "start", relax);
              bindOwn(b, "relax", "start", relax);
              if (has("decay")) bindOwn(b, "end", "start", relax + number("decay", 0));
            }
          }
        } else {
          b.lexeme = std::string(spec->lexeme);
          param("amount", std::to_string(number("amount", 0.5)), number("amount", 0.5), true);
          if (has("repetition")) param("repetition", args["repetition"]->text, number("repetition", 1), true);
        }
        break;
      case BehaviorType::Gaze:
      case BehaviorType::Pointing:
      case BehaviorType::Locomotion:
        param("target", args["target"]->text, 0.0, false);
        break;
      case BehaviorType::FaceLexeme:
      case BehaviorType::FaceShift:
        b.lexeme = toUpper(args["name"]->text);
        param("amount", std::to_string(number("amount", 0.5)), number("amount", 0.5), true);
        if (has("duration")) bindOwn(b, "end", "start", number("duration", 0));
        break;
      case BehaviorType::Wait:
        param("duration", args["duration"]->text, number("duration", 0), true);
        bindOwn(b, "end", "start", number("duration", 0));
        break;
      default:
        break;
    }
    return b_.place(std::move(b), base, block);
  }

  MpmlBuilder b_;
  Document& doc_;
  std::vector<Entity> entities_;
  std::string block_id_;
};

}  // namespace

void readMpml3d(const XmlSource& source, const ReadOptions& options, Document& out_doc, Diagnostics& out) {
  Mpml3dReader(source, options, out_doc, out).run();
}

void readMpml(const XmlSource& source, const ReadOptions& options, Document& out_doc, Diagnostics& out) {
  if (lower(localName(source.root().name())) == "mpml3d") {
    out_doc.language = Language::Mpml3d;
    readMpml3d(source, options, out_doc, out);
  } else {
    out_doc.language = Language::Mpml;
    readMpmlClassic(source, options, out_doc, out);
  }
}

}  // namespace anima::markup::detail
