#pragma once
// The BML 1.0 core behaviour types and their default sync points (bml/EXPECTATIONS.md §2).

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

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
// Whether sync is among defaultSyncPoints(type), without a pass over them: readers ask this for
// every sync attribute and every reference they resolve.
bool hasDefaultSyncPoint(BehaviorType type, std::string_view sync);

// The *Shift family changes the rest state and persists after end.
bool isPersistent(BehaviorType type);

}  // namespace anima::markup
