#pragma once
// The VRM 1.0 humanoid bone set (vrm-c/vrm-specification, VRMC_vrm-1.0/humanoid.md): 55 bones,
// 15 required, each with its specified parent. Anima's canonical body vocabulary.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace anima::character {

enum class HumanBone : uint8_t {
  hips, spine, chest, upperChest, neck, head, leftEye, rightEye, jaw,
  leftUpperLeg, leftLowerLeg, leftFoot, leftToes,
  rightUpperLeg, rightLowerLeg, rightFoot, rightToes,
  leftShoulder, leftUpperArm, leftLowerArm, leftHand,
  rightShoulder, rightUpperArm, rightLowerArm, rightHand,
  leftThumbMetacarpal, leftThumbProximal, leftThumbDistal,
  leftIndexProximal, leftIndexIntermediate, leftIndexDistal,
  leftMiddleProximal, leftMiddleIntermediate, leftMiddleDistal,
  leftRingProximal, leftRingIntermediate, leftRingDistal,
  leftLittleProximal, leftLittleIntermediate, leftLittleDistal,
  rightThumbMetacarpal, rightThumbProximal, rightThumbDistal,
  rightIndexProximal, rightIndexIntermediate, rightIndexDistal,
  rightMiddleProximal, rightMiddleIntermediate, rightMiddleDistal,
  rightRingProximal, rightRingIntermediate, rightRingDistal,
  rightLittleProximal, rightLittleIntermediate, rightLittleDistal,
};
inline constexpr int kHumanBoneCount = 55;

// The VRM 1.0 name, e.g. "leftUpperArm".
std::string_view humanBoneName(HumanBone bone);
// Inverse of humanBoneName (exact, case-sensitive); nullopt for anything else.
std::optional<HumanBone> humanBoneFromName(std::string_view name);
// The specified parent; nullopt for hips. Bones listed before their children (parent < child).
std::optional<HumanBone> humanBoneParent(HumanBone bone);
// One of the 15 bones VRM 1.0 requires.
bool humanBoneRequired(HumanBone bone);

inline HumanBone humanBoneAt(int index) { return static_cast<HumanBone>(index); }

}  // namespace anima::character
