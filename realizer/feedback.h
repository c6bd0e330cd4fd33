#pragma once
// BML 1.0 feedback (namespace http://www.bml-initiative.org/bml/bml-1.0), one element a line:
// blockProgress, syncPointProgress, warningFeedback, predictionFeedback. See DESIGN.md.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace anima::realizer {

enum class FeedbackKind : uint8_t { Prediction, BlockStart, Warning, SyncPoint, BlockEnd };

struct FeedbackEvent {
  double time_s = 0.0;  // realizer clock: when the line is due
  int sequence = 0;     // submission order of the block/document it belongs to
  FeedbackKind kind = FeedbackKind::SyncPoint;
  int64_t order = 0;    // stable tie-breaker: generation order
  std::string line;     // the XML element, no newline
};

// Sorts into delivery order: time, then earlier submissions first, then start < warnings <
// sync points < end, then generation order. A block's start precedes everything of it and its
// end follows everything of it.
void sortFeedback(std::vector<FeedbackEvent>& events);

// Formatting helpers. Times are printed with three decimals.
std::string blockProgressLine(std::string_view id, double global_s, std::string_view character);
std::string syncPointLine(std::string_view id, double time_s, double global_s, std::string_view character);
std::string warningLine(std::string_view id, std::string_view type, std::string_view text, std::string_view character);
std::string predictionLine(std::string_view block_id, double start_s, double end_s, std::string_view character);
std::string xmlEscape(std::string_view text);

}  // namespace anima::realizer
