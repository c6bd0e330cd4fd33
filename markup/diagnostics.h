#pragma once
// Diagnostics: every problem found in markup is data, never an exception or an assert.
// Printed as `FILE:LINE:COLUMN: error|warning: message [CODE]` (DESIGN.md, CLI).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace anima::markup {

// 1-based line and column; a tab counts as one column. {0,0} = no position (whole document).
struct SourcePos {
  uint32_t line = 0;
  uint32_t column = 0;
  friend bool operator==(const SourcePos&, const SourcePos&) = default;
};

enum class Severity : uint8_t { Error, Warning };

// The BML 1.0 warningFeedback types (BMLWarningFeedback.java; keep the mixed spelling).
// None: the diagnostic is for the user only (stderr, JSON) and never reaches a BML client,
// e.g. a dialect rewrite that the peer suites expect to be silent.
enum class BmlWarning : uint8_t {
  None,
  PARSING_FAILURE,
  NO_SUCH_TARGET,
  IMPOSSIBLE_TO_SCHEDULE,
  BEHAVIOR_TYPE_NOT_SUPPORTED,
  CUSTOM_BEHAVIOUR_NOT_SUPPORTED,
  CUSTOM_ATTRIBUTE_NOT_SUPPORTED,
  CANNOT_CREATE_BEHAVIOR,
};
std::string_view bmlWarningName(BmlWarning type);

struct Diagnostic {
  Severity severity = Severity::Error;
  // Stable code. For problems a BML client hears about it is the BML warning type's name
  // (PARSING_FAILURE, IMPOSSIBLE_TO_SCHEDULE, ...); for the rest a project code such as
  // DIALECT_DRAFT1 or EVENT_NEVER_SET.
  std::string code;
  BmlWarning bml_type = BmlWarning::None;
  std::string file;
  SourcePos pos;
  std::string message;
  // Id for warningFeedback: "block" or "block:behaviour"; empty = the document.
  std::string feedback_id;
  // Character the feedback is addressed to (empty = default character).
  std::string character;
};

// Collects diagnostics in the order they are found. Not thread-safe; one per document run.
class Diagnostics {
 public:
  void add(Diagnostic d) { items_.push_back(std::move(d)); }
  // Convenience: code is the BML type's name when bml_type is not None and code is empty.
  void report(Severity severity, BmlWarning bml_type, std::string code, std::string file,
              SourcePos pos, std::string message, std::string feedback_id = {});
  void error(BmlWarning bml_type, std::string file, SourcePos pos, std::string message,
             std::string feedback_id = {}) {
    report(Severity::Error, bml_type, {}, std::move(file), pos, std::move(message), std::move(feedback_id));
  }
  void warning(BmlWarning bml_type, std::string file, SourcePos pos, std::string message,
               std::string feedback_id = {}) {
    report(Severity::Warning, bml_type, {}, std::move(file), pos, std::move(message), std::move(feedback_id));
  }

  const std::vector<Diagnostic>& items() const { return items_; }
  std::vector<Diagnostic>& items() { return items_; }
  bool hasErrors() const;
  size_t size() const { return items_.size(); }
  void clear() { items_.clear(); }
  void append(const Diagnostics& other) { items_.insert(items_.end(), other.items_.begin(), other.items_.end()); }

 private:
  std::vector<Diagnostic> items_;
};

// `FILE:LINE:COL: severity: message [CODE]` (no trailing newline).
std::string formatDiagnostic(const Diagnostic& d);

}  // namespace anima::markup
