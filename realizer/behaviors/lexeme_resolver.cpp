#include "realizer/behaviors/lexeme_resolver.h"

#include "scheduler/lexicon.h"

namespace anima::realizer {
namespace {

using markup::BehaviorType;

bool has(std::string_view s, std::string_view part) { return s.find(part) != std::string_view::npos; }

void setParam(markup::Behavior& b, std::string_view name, std::string text) {
  for (auto& p : b.params)
    if (markup::sameName(p.name, name)) {
      p.text = std::move(text);
      p.numeric = false;
      return;
    }
  markup::Param p;
  p.name = std::string(name);
  p.text = std::move(text);
  b.params.push_back(std::move(p));
}

}  // namespace

std::string_view headLexemeByParts(std::string_view n) {
  const bool side_tilt = has(n, "TILT") || has(n, "ASIDE");
  if (has(n, "SHAKE") || has(n, "NEGAT")) return "SHAKE";
  if (has(n, "NOD") || has(n, "AFFIRM")) return "NOD";
  if (has(n, "LEFT")) return side_tilt ? "TILT_LEFT" : "TURN_LEFT";
  if (has(n, "RIGHT")) return side_tilt ? "TILT_RIGHT" : "TURN_RIGHT";
  if (has(n, "UP")) return "TURN_UP";
  if (has(n, "DOWN")) return "TURN_DOWN";
  if (side_tilt) return "TILT";
  return {};
}

void LexemeResolver::apply(markup::Document& doc, markup::Diagnostics& out) const {
  for (auto& block : doc.blocks) {
    for (auto& b : block.behaviors) {
      if (b.lexeme.empty()) continue;
      auto warn = [&](const std::string& message) {
        out.report(markup::Severity::Warning, markup::BmlWarning::CANNOT_CREATE_BEHAVIOR, {}, doc.file, b.pos, message,
                   block.id + ":" + b.id);
      };
      if (b.type == BehaviorType::Head) {
        if (scheduler::findLexiconEntry(b.type, b.lexeme)) continue;
        const std::string_view to = headLexemeByParts(b.lexeme);
        if (to.empty()) continue;
        warn("head " + b.id + ": lexeme '" + b.lexeme + "' read as " + std::string(to));
        b.lexeme = std::string(to);
      } else if (b.type == BehaviorType::Gesture) {
        const bool timed = scheduler::findLexiconEntry(b.type, b.lexeme) != nullptr;
        if (timed && lexicon_.find(b.lexeme)) continue;
        const GestureMatch m = lexicon_.resolve(b.lexeme);
        if (!m.form) continue;
        if (!m.exact) warn("gesture " + b.id + ": lexeme " + m.how);
        if (m.hand != 0 && !b.param("mode")) setParam(b, "mode", m.hand > 0 ? "RIGHT_HAND" : "LEFT_HAND");
        const std::string form = m.form->lexeme;
        std::string timing = scheduler::findLexiconEntry(b.type, form) ? form : m.form->timing;
        if (!scheduler::findLexiconEntry(b.type, timing)) timing = "BEAT";
        if (timing != form) setParam(b, "form", form);
        b.lexeme = timing;
      }
    }
  }
}

}  // namespace anima::realizer
