#include "character/rig.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace anima::character {
namespace {

using B = HumanBone;

// Bones turned onto the T-pose direction, each with the bone that gives its direction and that
// direction in the character frame.
struct Straighten {
  B bone;
  B child;
  glm::vec3 direction;
};
constexpr Straighten kStraighten[] = {
    {B::leftUpperArm, B::leftLowerArm, {1, 0, 0}},     {B::leftLowerArm, B::leftHand, {1, 0, 0}},
    {B::leftHand, B::leftMiddleProximal, {1, 0, 0}},   {B::rightUpperArm, B::rightLowerArm, {-1, 0, 0}},
    {B::rightLowerArm, B::rightHand, {-1, 0, 0}},      {B::rightHand, B::rightMiddleProximal, {-1, 0, 0}},
    {B::leftUpperLeg, B::leftLowerLeg, {0, -1, 0}},    {B::leftLowerLeg, B::leftFoot, {0, -1, 0}},
    {B::rightUpperLeg, B::rightLowerLeg, {0, -1, 0}},  {B::rightLowerLeg, B::rightFoot, {0, -1, 0}},
};

float uniformScale(const glm::vec3& s) { return (std::abs(s.x) + std::abs(s.y) + std::abs(s.z)) / 3.0f; }

// The character frame: +X to the character's left, +Y up (glTF's), +Z forward.
glm::quat characterFrame(const Character& c, const std::vector<glm::vec3>& pos) {
  auto lateral = [&](B l, B r) -> glm::vec3 {
    int a = c.bone(l), b = c.bone(r);
    if (a < 0 || b < 0) return glm::vec3(0.0f);
    glm::vec3 d = pos[a] - pos[b];
    d.y = 0.0f;
    return d;
  };
  glm::vec3 left = lateral(B::leftUpperLeg, B::rightUpperLeg);
  if (glm::length(left) < 1e-5f) left = lateral(B::leftUpperArm, B::rightUpperArm);
  if (glm::length(left) < 1e-5f) left = lateral(B::leftShoulder, B::rightShoulder);
  if (glm::length(left) < 1e-5f) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  left = glm::normalize(left);
  const glm::vec3 up(0.0f, 1.0f, 0.0f);
  const glm::vec3 forward = glm::normalize(glm::cross(left, up));
  return glm::normalize(glm::quat_cast(glm::mat3(left, up, forward)));
}

}  // namespace

glm::vec3 Rig::positionOf(HumanBone b) const {
  int j = joint(b);
  if (j < 0) return glm::vec3(0.0f);
  return glm::conjugate(frame) * tpose_position_m[static_cast<size_t>(j)];
}

HumanBone mirrorBone(HumanBone bone) {
  const std::string_view name = humanBoneName(bone);
  std::string other;
  if (name.rfind("left", 0) == 0) other = "right" + std::string(name.substr(4));
  else if (name.rfind("right", 0) == 0) other = "left" + std::string(name.substr(5));
  else return bone;
  return humanBoneFromName(other).value_or(bone);
}

Rig buildRig(const Character& c) {
  Rig rig;
  const size_t n = c.joints.size();
  rig.skeleton.names.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const Joint& j = c.joints[i];
    rig.skeleton.names.push_back(j.name);
    rig.skeleton.parents.push_back(static_cast<std::int16_t>(j.parent));
    rig.skeleton.rest_local.push_back({j.translation, j.rotation, j.scale});
  }
  rig.bone = c.humanoid;

  // Rest pose in model space (rotation, position, uniform scale).
  std::vector<glm::quat> rot(n);
  std::vector<glm::vec3> pos(n);
  std::vector<float> scale(n);
  for (size_t i = 0; i < n; ++i) {
    const Joint& j = c.joints[i];
    if (j.parent < 0) {
      rot[i] = j.rotation;
      pos[i] = j.translation;
      scale[i] = uniformScale(j.scale);
    } else {
      const auto p = static_cast<size_t>(j.parent);
      rot[i] = glm::normalize(rot[p] * j.rotation);
      pos[i] = pos[p] + rot[p] * (j.translation * scale[p]);
      scale[i] = scale[p] * uniformScale(j.scale);
    }
  }
  rig.frame = characterFrame(c, pos);

  // The reference T-pose: the same joints with the listed bones turned onto their directions.
  rig.tpose_local.resize(n);
  rig.tpose_position_m.resize(n);
  std::vector<glm::quat> trot(n);
  std::vector<int> straighten(n, -1);
  for (int k = 0; k < static_cast<int>(std::size(kStraighten)); ++k) {
    int j = c.bone(kStraighten[k].bone);
    if (j >= 0 && c.bone(kStraighten[k].child) >= 0) straighten[static_cast<size_t>(j)] = k;
  }
  for (size_t i = 0; i < n; ++i) {
    const Joint& j = c.joints[i];
    const glm::quat parent_rot = j.parent < 0 ? glm::quat(1.0f, 0.0f, 0.0f, 0.0f) : trot[static_cast<size_t>(j.parent)];
    const glm::vec3 parent_pos = j.parent < 0 ? glm::vec3(0.0f) : rig.tpose_position_m[static_cast<size_t>(j.parent)];
    const float parent_scale = j.parent < 0 ? 1.0f : scale[static_cast<size_t>(j.parent)];
    rig.tpose_position_m[i] = j.parent < 0 ? j.translation : parent_pos + parent_rot * (j.translation * parent_scale);
    glm::quat r = glm::normalize(parent_rot * j.rotation);
    if (straighten[i] >= 0) {
      const Straighten& s = kStraighten[straighten[i]];
      // The child's offset is its rest translation, carried by this joint's rotation.
      const glm::vec3 child_offset = c.joints[static_cast<size_t>(c.bone(s.child))].translation;
      // The child may hang below intermediate joints; its rest offset through them is close
      // enough to give the bone's direction.
      const glm::vec3 d = r * child_offset;
      if (glm::length(d) > 1e-6f) {
        const glm::vec3 want = rig.frame * s.direction;
        const float cosine = glm::dot(glm::normalize(d), want);
        if (cosine < 0.99985f) r = glm::normalize(body::rotationBetween(d, want) * r);  // off by more than ~1 degree
      }
    }
    trot[i] = r;
    rig.tpose_local[i] = glm::normalize(glm::conjugate(parent_rot) * r);
  }

  rig.pre.assign(n, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  rig.post.assign(n, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  for (int b = 0; b < kHumanBoneCount; ++b) {
    int j = rig.bone[static_cast<size_t>(b)];
    if (j < 0) continue;
    const auto ju = static_cast<size_t>(j);
    const int p = c.joints[ju].parent;
    const glm::quat parent_rot = p < 0 ? glm::quat(1.0f, 0.0f, 0.0f, 0.0f) : trot[static_cast<size_t>(p)];
    rig.pre[ju] = glm::normalize(glm::conjugate(parent_rot) * rig.frame);
    rig.post[ju] = glm::normalize(glm::conjugate(rig.frame) * trot[ju]);
  }
  if (int h = rig.joint(B::hips); h >= 0) {
    rig.hips_parent = c.joints[static_cast<size_t>(h)].parent;
    if (rig.hips_parent >= 0) {
      rig.hips_parent_model = rot[static_cast<size_t>(rig.hips_parent)];
      rig.hips_parent_scale = std::max(scale[static_cast<size_t>(rig.hips_parent)], 1e-6f);
    }
  }

  // Size: the head's height above the lowest foot, plus a head's length.
  float top = 0.0f, bottom = 0.0f;
  bool any = false;
  for (size_t i = 0; i < n; ++i) {
    const float y = (glm::conjugate(rig.frame) * rig.tpose_position_m[i]).y;
    if (!any) top = bottom = y;
    top = std::max(top, y);
    bottom = std::min(bottom, y);
    any = true;
  }
  if (rig.has(B::head)) top = rig.positionOf(B::head).y + 0.12f * (top - bottom > 0.5f ? (top - bottom) / 1.6f : 1.0f);
  if (rig.has(B::leftFoot)) bottom = std::min(bottom, rig.positionOf(B::leftFoot).y);
  if (top - bottom > 1e-3f) rig.height_m = top - bottom;
  if (rig.has(B::rightUpperArm) && rig.has(B::rightLowerArm)) {
    float len = glm::length(rig.positionOf(B::rightLowerArm) - rig.positionOf(B::rightUpperArm));
    if (rig.has(B::rightHand)) len += glm::length(rig.positionOf(B::rightHand) - rig.positionOf(B::rightLowerArm));
    else len *= 1.9f;
    if (len > 1e-3f) rig.arm_length_m = len;
  }
  return rig;
}

void toLocal(const Rig& rig, const NormalizedPose& pose, std::span<body::Transform> out_local) {
  const size_t n = rig.skeleton.rest_local.size();
  for (size_t i = 0; i < n && i < out_local.size(); ++i) out_local[i] = rig.skeleton.rest_local[i];
  for (int b = 0; b < kHumanBoneCount; ++b) {
    const int j = rig.bone[static_cast<size_t>(b)];
    if (j < 0 || static_cast<size_t>(j) >= out_local.size()) continue;
    const auto ju = static_cast<size_t>(j);
    out_local[ju].rotation = glm::normalize(rig.pre[ju] * pose.rotation[static_cast<size_t>(b)] * rig.post[ju]);
  }
  if (int h = rig.joint(HumanBone::hips); h >= 0 && static_cast<size_t>(h) < out_local.size()) {
    const glm::vec3 offset_model = rig.frame * pose.hips_offset_m;
    out_local[static_cast<size_t>(h)].translation +=
        glm::conjugate(rig.hips_parent_model) * offset_model / rig.hips_parent_scale;
  }
}

}  // namespace anima::character
