#include "markup/behavior_types.h"

#include <array>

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
  // Only names of the same length and first letter are compared in full.
  for (size_t i = 0; i < kNames.size(); ++i) {
    const std::string_view candidate = kNames[i];
    if (candidate.size() != name.size() || candidate[0] != name[0]) continue;
    size_t k = 1;
    while (k < name.size() && candidate[k] == name[k]) ++k;
    if (k == name.size()) return static_cast<BehaviorType>(i);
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
