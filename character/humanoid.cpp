// The VRM 1.0 humanoid bone table: names, parents and required flags (humanoid.md).

#include "character/humanoid.h"

namespace anima::character {
namespace {

struct BoneRow {
  std::string_view name;
  int parent;  // index into kBones, -1 for the root
  bool required;
};

constexpr std::array<BoneRow, kHumanBoneCount> kBones = {{
    {"hips", -1, true},  {"spine", 0, true}, {"chest", 1, false}, {"upperChest", 2, false},
    {"neck", 3, false},  {"head", 4, true},  {"leftEye", 5, false}, {"rightEye", 5, false},
    {"jaw", 5, false},
    {"leftUpperLeg", 0, true}, {"leftLowerLeg", 9, true}, {"leftFoot", 10, true}, {"leftToes", 11, false},
    {"rightUpperLeg", 0, true}, {"rightLowerLeg", 13, true}, {"rightFoot", 14, true}, {"rightToes", 15, false},
    {"leftShoulder", 3, false}, {"leftUpperArm", 17, true}, {"leftLowerArm", 18, true}, {"leftHand", 19, true},
    {"rightShoulder", 3, false}, {"rightUpperArm", 21, true}, {"rightLowerArm", 22, true}, {"rightHand", 23, true},
    {"leftThumbMetacarpal", 20, false}, {"leftThumbProximal", 25, false}, {"leftThumbDistal", 26, false},
    {"leftIndexProximal", 20, false}, {"leftIndexIntermediate", 28, false}, {"leftIndexDistal", 29, false},
    {"leftMiddleProximal", 20, false}, {"leftMiddleIntermediate", 31, false}, {"leftMiddleDistal", 32, false},
    {"leftRingProximal", 20, false}, {"leftRingIntermediate", 34, false}, {"leftRingDistal", 35, false},
    {"leftLittleProximal", 20, false}, {"leftLittleIntermediate", 37, false}, {"leftLittleDistal", 38, false},
    {"rightThumbMetacarpal", 24, false}, {"rightThumbProximal", 40, false}, {"rightThumbDistal", 41, false},
    {"rightIndexProximal", 24, false}, {"rightIndexIntermediate", 43, false}, {"rightIndexDistal", 44, false},
    {"rightMiddleProximal", 24, false}, {"rightMiddleIntermediate", 46, false}, {"rightMiddleDistal", 47, false},
    {"rightRingProximal", 24, false}, {"rightRingIntermediate", 49, false}, {"rightRingDistal", 50, false},
    {"rightLittleProximal", 24, false}, {"rightLittleIntermediate", 52, false}, {"rightLittleDistal", 53, false},
}};

}  // namespace

std::string_view humanBoneName(HumanBone bone) { return kBones[static_cast<int>(bone)].name; }

std::optional<HumanBone> humanBoneFromName(std::string_view name) {
  for (int i = 0; i < kHumanBoneCount; ++i) {
    if (kBones[i].name == name) return humanBoneAt(i);
  }
  return std::nullopt;
}

std::optional<HumanBone> humanBoneParent(HumanBone bone) {
  const int p = kBones[static_cast<int>(bone)].parent;
  if (p < 0) return std::nullopt;
  return humanBoneAt(p);
}

bool humanBoneRequired(HumanBone bone) { return kBones[static_cast<int>(bone)].required; }

}  // namespace anima::character
