// Unit dual quaternions for rigid transforms (rotation + translation, no scale).
//
// q = real + eps * dual with dual = 0.5 * t * real (t as a pure quaternion). Used by dual
// quaternion skinning (skinning.h) and available for blending rigid transforms.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace anima::body {

struct DualQuat {
  glm::quat real{1.0f, 0.0f, 0.0f, 0.0f};  // the rotation
  glm::quat dual{0.0f, 0.0f, 0.0f, 0.0f};  // 0.5 * translation * rotation

  // Rigid transform: rotate by `rotation` (unit), then translate by `translation` (metres).
  static DualQuat fromRigid(const glm::quat& rotation, const glm::vec3& translation);
  // The rigid part of an affine matrix (upper 3x3 orthonormalised; scale and shear dropped).
  static DualQuat fromMatrix(const glm::mat4& m);
};

DualQuat operator*(const DualQuat& a, const DualQuat& b);  // a after b
DualQuat operator*(const DualQuat& a, float s);
DualQuat operator+(const DualQuat& a, const DualQuat& b);

// Divides by |real| (a blended dual quaternion becomes a rigid transform again). Identity if zero.
DualQuat normalize(const DualQuat& dq);
// Translation encoded by a unit dual quaternion, metres.
glm::vec3 translationOf(const DualQuat& dq);
// Applies a unit dual quaternion to a point / to a direction (rotation only).
glm::vec3 transformPoint(const DualQuat& dq, const glm::vec3& p);
glm::vec3 transformVector(const DualQuat& dq, const glm::vec3& v);
glm::mat4 toMatrix(const DualQuat& dq);

}  // namespace anima::body
