#pragma once
// The BML 1.0 core behaviour types and their default sync points (bml/EXPECTATIONS.md §2).

#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string_view>

#include "markup/names.h"

namespace anima::markup {

enum class BehaviorType : uint8_t {
  Speech,
  Gesture,
  Pointing,
  Head,
  HeadDirectionShift,
  Gaze,
  GazeShift,
  FaceLexeme,
  FaceFacs,
  FaceShift,
  Face,
  Locomotion,
  Posture,
  PostureShift,
  Wait,
};
inline constexpr int kBehaviorTypeCount = 15;

// BML 1.0 element name ("headDirectionShift").
std::string_view behaviorTypeName(BehaviorType type);
// Inverse of behaviorTypeName; exact spelling.
std::optional<BehaviorType> behaviorTypeFromName(std::string_view name);

// Default sync points of the type, in their required order (start first, end last).
std::span<const std::string_view> defaultSyncPoints(BehaviorType type);
// Whether sync is among defaultSyncPoints(type), without a pass over them. Inline: readers ask
// this for every sync attribute and every reference they resolve, and a call costs as much.
inline bool hasDefaultSyncPoint(BehaviorType type, std::string_view sync) {
  // The sync point names of every type, by length, as bits: start, ready, strokeStart, stroke,
  // strokeEnd, relax, end, attackPeak.
  unsigned bit;
  switch (sync.size()) {
    case 3: if (!sameName(sync, "end")) return false; bit = 1u << 6; break;
    case 5:
      if (sameName(sync, "start")) bit = 1u << 0;
      else if (sameName(sync, "ready")) bit = 1u << 1;
      else if (sameName(sync, "relax")) bit = 1u << 5;
      else return false;
      break;
    case 6: if (!sameName(sync, "stroke")) return false; bit = 1u << 3; break;
    case 9: if (!sameName(sync, "strokeEnd")) return false; bit = 1u << 4; break;
    case 10: if (!sameName(sync, "attackPeak")) return false; bit = 1u << 7; break;
    case 11: if (!sameName(sync, "strokeStart")) return false; bit = 1u << 2; break;
    default: return false;
  }
  unsigned points;  // as defaultSyncPoints lists them
  switch (type) {
    case BehaviorType::Gesture:
    case BehaviorType::Pointing:
    case BehaviorType::Head: points = 0x7F; break;  // kGesture
    case BehaviorType::Gaze:
    case BehaviorType::Posture: points = 0x63; break;  // kGaze
    case BehaviorType::FaceLexeme:
    case BehaviorType::FaceFacs:
    case BehaviorType::Face: points = 0xE1; break;  // kFace
    default: points = 0x41; break;  // kStartEnd
  }
  return (points & bit) != 0;
}

// The *Shift family changes the rest state and persists after end.
bool isPersistent(BehaviorType type);

}  // namespace anima::markup
