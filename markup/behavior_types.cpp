#include "markup/behavior_types.h"

#include <array>
#include <cstring>

#include "markup/ir.h"

namespace anima::markup {
namespace {

constexpr std::array<std::string_view, kBehaviorTypeCount> kNames = {
    "speech", "gesture", "pointing", "head", "headDirectionShift", "gaze", "gazeShift", "faceLexeme",
    "faceFacs", "faceShift", "face", "locomotion", "posture", "postureShift", "wait"};

constexpr std::array<std::string_view, 2> kStartEnd = {"start", "end"};
constexpr std::array<std::string_view, 7> kGesture = {"start", "ready", "strokeStart", "stroke",
                                                      "strokeEnd", "relax", "end"};
constexpr std::array<std::string_view, 4> kGaze = {"start", "ready", "relax", "end"};
constexpr std::array<std::string_view, 4> kFace = {"start", "attackPeak", "relax", "end"};

}  // namespace

std::string_view behaviorTypeName(BehaviorType type) { return kNames[static_cast<size_t>(type)]; }

std::optional<BehaviorType> behaviorTypeFromName(std::string_view name) {
  // Every element name is looked up here: by length first, so that at most four names are
  // compared, and those of a known size.
  using T = BehaviorType;
  switch (name.size()) {
    case 4:
      if (sameName(name, "head")) return T::Head;
      if (sameName(name, "gaze")) return T::Gaze;
      if (sameName(name, "face")) return T::Face;
      if (sameName(name, "wait")) return T::Wait;
      break;
    case 6: if (sameName(name, "speech")) return T::Speech; break;
    case 7:
      if (sameName(name, "gesture")) return T::Gesture;
      if (sameName(name, "posture")) return T::Posture;
      break;
    case 8:
      if (sameName(name, "pointing")) return T::Pointing;
      if (sameName(name, "faceFacs")) return T::FaceFacs;
      break;
    case 9:
      if (sameName(name, "gazeShift")) return T::GazeShift;
      if (sameName(name, "faceShift")) return T::FaceShift;
      break;
    case 10:
      if (sameName(name, "faceLexeme")) return T::FaceLexeme;
      if (sameName(name, "locomotion")) return T::Locomotion;
      break;
    case 12: if (sameName(name, "postureShift")) return T::PostureShift; break;
    case 18: if (sameName(name, "headDirectionShift")) return T::HeadDirectionShift; break;
    default: break;
  }
  return std::nullopt;
}

std::span<const std::string_view> defaultSyncPoints(BehaviorType type) {
  switch (type) {
    case BehaviorType::Gesture:
    case BehaviorType::Pointing:
    case BehaviorType::Head: return kGesture;
    case BehaviorType::Gaze:
    case BehaviorType::Posture: return kGaze;
    case BehaviorType::FaceLexeme:
    case BehaviorType::FaceFacs:
    case BehaviorType::Face: return kFace;
    case BehaviorType::Speech:
    case BehaviorType::HeadDirectionShift:
    case BehaviorType::GazeShift:
    case BehaviorType::FaceShift:
    case BehaviorType::Locomotion:
    case BehaviorType::PostureShift:
    case BehaviorType::Wait: return kStartEnd;
  }
  return kStartEnd;
}

bool isPersistent(BehaviorType type) {
  return type == BehaviorType::HeadDirectionShift || type == BehaviorType::GazeShift ||
         type == BehaviorType::FaceShift || type == BehaviorType::PostureShift;
}

std::string_view languageName(Language language) {
  switch (language) {
    case Language::Unknown: return "unknown";
    case Language::Bml: return "bml";
    case Language::Fml: return "fml";
    case Language::Vhml: return "vhml";
    case Language::Mpml: return "mpml";
    case Language::Mpml3d: return "mpml3d";
  }
  return "unknown";
}

std::string_view compositionName(Composition composition) {
  switch (composition) {
    case Composition::Merge: return "MERGE";
    case Composition::Append: return "APPEND";
    case Composition::Replace: return "REPLACE";
  }
  return "MERGE";
}

}  // namespace anima::markup
