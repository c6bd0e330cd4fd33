// Rigid transforms with scale (TRS) on GLM quaternions.
//
// A Transform is the local pose of one joint: translation in the parent's space (metres),
// rotation as a unit quaternion, scale as per-axis factors. Composition follows glTF node
// semantics: M = T * R * S.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace anima::body {

struct Transform {
  glm::vec3 translation{0.0f};            // in the parent's space, metres
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // unit quaternion (w, x, y, z)
  glm::vec3 scale{1.0f};                   // per-axis factors

  static Transform identity() { return {}; }
};

// M = T * R * S as a 4x4 matrix (column-major, glTF order).
glm::mat4 toMatrix(const Transform& t);

// parent * child: the child's transform expressed in the parent's parent space.
// Exact for uniform scale; with non-uniform scale it keeps TRS form (the shear is dropped).
Transform compose(const Transform& parent, const Transform& child);

// The inverse, exact for uniform scale.
Transform inverse(const Transform& t);

// Applies the transform to a point (scale, rotate, translate).
glm::vec3 transformPoint(const Transform& t, const glm::vec3& p);

// Unit quaternion that rotates unit-length direction `from` onto `to` by the shortest arc.
// Antiparallel inputs rotate by pi about an arbitrary axis perpendicular to `from`.
// Inputs need not be normalised; a zero-length input gives the identity.
glm::quat rotationBetween(const glm::vec3& from, const glm::vec3& to);

// q or -q, whichever lies in the same hemisphere as `reference` (dot >= 0).
inline glm::quat alignHemisphere(const glm::quat& q, const glm::quat& reference) {
  return glm::dot(q, reference) < 0.0f ? -q : q;
}

// Normalises q; returns the identity if q is (nearly) zero or not finite.
glm::quat safeNormalize(const glm::quat& q);

// Rotation angle of a unit quaternion, radians in [0, pi].
float rotationAngle(const glm::quat& q);

}  // namespace anima::body
