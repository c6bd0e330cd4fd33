#include "markup/diagnostics.h"

namespace anima::markup {

std::string_view bmlWarningName(BmlWarning type) {
  switch (type) {
    case BmlWarning::None: return "";
    case BmlWarning::PARSING_FAILURE: return "PARSING_FAILURE";
    case BmlWarning::NO_SUCH_TARGET: return "NO_SUCH_TARGET";
    case BmlWarning::IMPOSSIBLE_TO_SCHEDULE: return "IMPOSSIBLE_TO_SCHEDULE";
    case BmlWarning::BEHAVIOR_TYPE_NOT_SUPPORTED: return "BEHAVIOR_TYPE_NOT_SUPPORTED";
    case BmlWarning::CUSTOM_BEHAVIOUR_NOT_SUPPORTED: return "CUSTOM_BEHAVIOUR_NOT_SUPPORTED";
    case BmlWarning::CUSTOM_ATTRIBUTE_NOT_SUPPORTED: return "CUSTOM_ATTRIBUTE_NOT_SUPPORTED";
    case BmlWarning::CANNOT_CREATE_BEHAVIOR: return "CANNOT_CREATE_BEHAVIOR";
  }
  return "";
}

void Diagnostics::report(Severity severity, BmlWarning bml_type, std::string code, std::string file,
                         SourcePos pos, std::string message, std::string feedback_id) {
  Diagnostic d;
  d.severity = severity;
  d.bml_type = bml_type;
  d.code = code.empty() ? std::string(bmlWarningName(bml_type)) : std::move(code);
  d.file = std::move(file);
  d.pos = pos;
  d.message = std::move(message);
  d.feedback_id = std::move(feedback_id);
  items_.push_back(std::move(d));
}

bool Diagnostics::hasErrors() const {
  for (const auto& d : items_)
    if (d.severity == Severity::Error) return true;
  return false;
}

std::string formatDiagnostic(const Diagnostic& d) {
  std::string out = d.file.empty() ? std::string("<input>") : d.file;
  out += ':';
  out += std::to_string(d.pos.line == 0 ? 1 : d.pos.line);
  out += ':';
  out += std::to_string(d.pos.column == 0 ? 1 : d.pos.column);
  out += d.severity == Severity::Error ? ": error: " : ": warning: ";
  out += d.message;
  out += " [";
  out += d.code;
  out += ']';
  return out;
}

}  // namespace anima::markup
