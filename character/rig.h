#pragma once
// The rig adapter: a Character seen as a body::Skeleton with a *normalized humanoid* on top, so
// that every behaviour is written once, in one space, for any humanoid glTF/VRM.
//
// Normalized space (three-vrm's "normalized bones", VRM 1.0 humanoid.md): the character frame has
// +X to the character's left, +Y up and +Z forward; every humanoid bone has a normalized local
// rotation n_b, the identity in the reference T-pose (arms along +-X, legs down, palms down).
// Normalized rotations compose down the humanoid tree in character axes (G_b = G_parent * n_b),
// and the joint's local rotation in the file is
//     local_b = pre_b * n_b * post_b,   pre_b = conj(P_parent) * C,  post_b = conj(C) * P_b,
// where C is the character frame in model space and P the model-space rotations of the
// reference T-pose. A character whose bind pose is not a T-pose (an A-pose, RobotExpressive's
// arms) gets its arm and leg bones turned onto the T-pose directions first, so the same n_b
// means the same posture on every character. Changes of n_b between frames are changes of the
// file's local rotations up to a fixed conjugation: speeds and accelerations carry over.

#include <array>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "body/skeleton.h"
#include "body/transform.h"
#include "character/character.h"
#include "character/humanoid.h"

namespace anima::character {

struct Rig {
  body::Skeleton skeleton;                 // every joint of the Character, same indices
  std::array<int, kHumanBoneCount> bone{}; // joint index per humanoid bone, -1 = absent
  glm::quat frame{1.0f, 0.0f, 0.0f, 0.0f}; // C: character frame -> model space
  std::vector<glm::quat> pre;              // per joint (identity for non-humanoid joints)
  std::vector<glm::quat> post;             // per joint
  std::vector<glm::quat> tpose_local;      // per joint: local rotation in the reference T-pose
  std::vector<glm::vec3> tpose_position_m; // per joint: model-space position in the T-pose
  int hips_parent = -1;                    // the hips' parent joint, -1 = a root
  glm::quat hips_parent_model{1.0f, 0.0f, 0.0f, 0.0f};  // its model rotation (rest)
  float hips_parent_scale = 1.0f;          // its uniform model scale (rest)
  float height_m = 1.7f;                   // head top estimate above the feet, character units
  float arm_length_m = 0.55f;              // upper arm + lower arm, T-pose

  bool has(HumanBone b) const { return bone[static_cast<int>(b)] >= 0; }
  int joint(HumanBone b) const { return bone[static_cast<int>(b)]; }
  // T-pose position of a humanoid bone in the character frame (metres), {0} when absent.
  glm::vec3 positionOf(HumanBone b) const;
};

// Builds the rig from a character whose humanoid mapping is filled (mapHumanoid / VRMC_vrm).
// Works with any subset of bones; behaviours skip what is absent.
Rig buildRig(const Character& character);

// A pose in normalized humanoid space: one rotation per humanoid bone (character axes) and the
// hips' offset from their rest position (character frame, metres).
struct NormalizedPose {
  std::array<glm::quat, kHumanBoneCount> rotation;
  glm::vec3 hips_offset_m{0.0f};
  NormalizedPose() { rotation.fill(glm::quat(1.0f, 0.0f, 0.0f, 0.0f)); }
};

// Local joint transforms (parent space, the file's units) for a normalized pose. Joints that are
// not humanoid bones keep their rest transform; out_local has one entry per joint.
void toLocal(const Rig& rig, const NormalizedPose& pose, std::span<body::Transform> out_local);

// Mirror of a normalized rotation across the character's sagittal plane (left <-> right).
inline glm::quat mirrored(const glm::quat& q) { return glm::quat(q.w, q.x, -q.y, -q.z); }

// The bone on the other side (leftHand <-> rightHand); itself for the centre line.
HumanBone mirrorBone(HumanBone bone);

}  // namespace anima::character
