// The default character's skeleton: VRM 1.0 humanoid bones (humanoid.md) at hand-measured
// proportions of a 1.7 m adult in T-pose, facing +Z, Y up, feet at Y = 0, left on +X.

#include <glm/gtc/matrix_transform.hpp>

#include "character/detail/default_parts.h"

namespace anima::character::detail {
namespace {

using B = HumanBone;

glm::vec3 leftSide(B bone) {
  switch (bone) {
    case B::leftEye: return {0.032f, 1.628f, 0.072f};
    case B::leftUpperLeg: return {0.09f, 0.91f, 0.0f};
    case B::leftLowerLeg: return {0.09f, 0.50f, 0.005f};
    case B::leftFoot: return {0.09f, 0.085f, -0.005f};
    case B::leftToes: return {0.09f, 0.025f, 0.12f};
    case B::leftShoulder: return {0.025f, 1.40f, 0.0f};
    case B::leftUpperArm: return {0.17f, 1.40f, 0.0f};
    case B::leftLowerArm: return {0.45f, 1.40f, 0.0f};
    case B::leftHand: return {0.70f, 1.40f, 0.0f};
    case B::leftThumbMetacarpal: return {0.715f, 1.385f, 0.025f};
    case B::leftThumbProximal: return {0.745f, 1.38f, 0.05f};
    case B::leftThumbDistal: return {0.772f, 1.378f, 0.065f};
    case B::leftIndexProximal: return {0.79f, 1.40f, 0.03f};
    case B::leftIndexIntermediate: return {0.83f, 1.40f, 0.032f};
    case B::leftIndexDistal: return {0.855f, 1.40f, 0.033f};
    case B::leftMiddleProximal: return {0.795f, 1.40f, 0.01f};
    case B::leftMiddleIntermediate: return {0.84f, 1.40f, 0.01f};
    case B::leftMiddleDistal: return {0.868f, 1.40f, 0.01f};
    case B::leftRingProximal: return {0.79f, 1.40f, -0.01f};
    case B::leftRingIntermediate: return {0.832f, 1.40f, -0.011f};
    case B::leftRingDistal: return {0.858f, 1.40f, -0.012f};
    case B::leftLittleProximal: return {0.78f, 1.40f, -0.03f};
    case B::leftLittleIntermediate: return {0.812f, 1.40f, -0.032f};
    case B::leftLittleDistal: return {0.832f, 1.40f, -0.033f};
    default: return {0.0f, 0.0f, 0.0f};
  }
}

}  // namespace

glm::vec3 defaultBonePosition(HumanBone bone) {
  switch (bone) {
    case B::hips: return {0.0f, 0.95f, 0.0f};
    case B::spine: return {0.0f, 1.05f, 0.0f};
    case B::chest: return {0.0f, 1.17f, 0.0f};
    case B::upperChest: return {0.0f, 1.29f, 0.0f};
    case B::neck: return {0.0f, 1.45f, -0.01f};
    case B::head: return {0.0f, 1.53f, 0.0f};
    case B::jaw: return {0.0f, 1.585f, 0.015f};
    default: break;
  }
  const std::string_view name = humanBoneName(bone);
  if (name.rfind("right", 0) == 0) {
    // Mirror of the left bone with the same suffix.
    const std::string left = "left" + std::string(name.substr(5));
    const glm::vec3 p = leftSide(*humanBoneFromName(left));
    return {-p.x, p.y, p.z};
  }
  return leftSide(bone);
}

void buildDefaultSkeleton(Character& c) {
  // Children per bone in table order; depth-first from hips gives parent < child.
  std::vector<std::vector<int>> children(kHumanBoneCount);
  for (int b = 1; b < kHumanBoneCount; ++b) {
    children[static_cast<size_t>(*humanBoneParent(humanBoneAt(b)))].push_back(b);
  }
  std::vector<int> order;
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const int b = stack.back();
    stack.pop_back();
    order.push_back(b);
    const auto& ch = children[static_cast<size_t>(b)];
    for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
  }
  std::vector<int> joint_of_bone(kHumanBoneCount, -1);
  for (int b : order) {
    const HumanBone bone = humanBoneAt(b);
    Joint j;
    j.name = std::string(humanBoneName(bone));
    const auto parent = humanBoneParent(bone);
    j.parent = parent ? joint_of_bone[static_cast<size_t>(*parent)] : -1;
    j.translation = defaultBonePosition(bone) - (parent ? defaultBonePosition(*parent) : glm::vec3(0.0f));
    joint_of_bone[static_cast<size_t>(b)] = static_cast<int>(c.joints.size());
    c.humanoid[static_cast<size_t>(b)] = static_cast<int>(c.joints.size());
    c.joints.push_back(j);
  }
  Skin skin;
  skin.name = "Armature";
  skin.skeleton = 0;
  for (size_t j = 0; j < c.joints.size(); ++j) skin.joints.push_back(static_cast<int>(j));
  const auto model = restModelTransforms(c);
  for (const glm::mat4& m : model) skin.inverse_bind.push_back(glm::inverse(m));
  c.skins.push_back(std::move(skin));
  c.humanoid_source = HumanoidSource::Vrm1;
}

}  // namespace anima::character::detail
