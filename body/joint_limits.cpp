// Joint limits: per-axis Euler clamping, and swing-twist limits (Baerlocher & Boulic 2001,
// "Parametrization and range of motion of the ball-and-socket joint").
#include "body/joint_limits.h"

#include <cmath>

#include "body/transform.h"

namespace anima::body {

void swingTwist(const glm::quat& q, const glm::vec3& axis, glm::quat& out_swing,
                glm::quat& out_twist) {
  const glm::vec3 v(q.x, q.y, q.z);
  const glm::vec3 p = axis * glm::dot(v, axis);
  glm::quat twist(q.w, p.x, p.y, p.z);
  const float len2 = glm::dot(twist, twist);
  // Swing of pi exactly: the twist is undefined; take none.
  twist = len2 > 1e-12f ? twist * (1.0f / std::sqrt(len2)) : glm::quat(1, 0, 0, 0);
  out_twist = twist;
  out_swing = q * glm::conjugate(twist);
}

namespace {

// Signed twist angle (radians, (-pi, pi]) of a twist quaternion about axis.
float twistAngle(const glm::quat& twist, const glm::vec3& axis) {
  const float s = glm::dot(glm::vec3(twist.x, twist.y, twist.z), axis);
  float a = 2.0f * std::atan2(s, twist.w);
  if (a > std::numbers::pi_v<float>) a -= 2.0f * std::numbers::pi_v<float>;
  if (a < -std::numbers::pi_v<float>) a += 2.0f * std::numbers::pi_v<float>;
  return a;
}

}  // namespace

glm::quat applyLimit(const glm::quat& local_rotation, const JointLimit& limit) {
  if (limit.type == LimitType::kNone) return local_rotation;
  const glm::quat rel = safeNormalize(glm::conjugate(limit.reference) * local_rotation);
  glm::quat out = rel;
  if (limit.type == LimitType::kEuler) {
    glm::vec3 a = eulerFromQuat(rel, limit.order);
    a = glm::clamp(a, limit.min_rad, limit.max_rad);
    out = quatFromEuler(a, limit.order);
  } else {
    glm::quat swing, twist;
    swingTwist(rel, limit.twist_axis, swing, twist);
    const float ta = glm::clamp(twistAngle(twist, limit.twist_axis), limit.twist_min_rad,
                                limit.twist_max_rad);
    twist = glm::angleAxis(ta, limit.twist_axis);
    swing = alignHemisphere(swing, glm::quat(1, 0, 0, 0));
    const float sa = rotationAngle(swing);
    if (sa > limit.swing_max_rad && sa > 1e-7f) {
      const glm::vec3 axis = glm::normalize(glm::vec3(swing.x, swing.y, swing.z));
      swing = glm::angleAxis(glm::max(limit.swing_max_rad, 0.0f), axis);
    }
    out = swing * twist;
  }
  return safeNormalize(limit.reference * out);
}

bool withinLimit(const glm::quat& local_rotation, const JointLimit& limit, float tol) {
  if (limit.type == LimitType::kNone) return true;
  const glm::quat rel = safeNormalize(glm::conjugate(limit.reference) * local_rotation);
  if (limit.type == LimitType::kEuler) {
    const glm::vec3 a = eulerFromQuat(rel, limit.order);
    for (int i = 0; i < 3; ++i) {
      if (a[i] < limit.min_rad[i] - tol || a[i] > limit.max_rad[i] + tol) return false;
    }
    return true;
  }
  glm::quat swing, twist;
  swingTwist(rel, limit.twist_axis, swing, twist);
  const float ta = twistAngle(twist, limit.twist_axis);
  if (ta < limit.twist_min_rad - tol || ta > limit.twist_max_rad + tol) return false;
  return rotationAngle(swing) <= limit.swing_max_rad + tol;
}

}  // namespace anima::body
