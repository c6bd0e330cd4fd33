// Joint limits per degree of freedom for IK: per-axis Euler ranges or swing-twist.
#pragma once

#include <numbers>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "body/euler.h"

namespace anima::body {

enum class LimitType : unsigned char {
  kNone,
  kEuler,       // each Euler angle of `order` within [min_rad[i], max_rad[i]]; min = max locks a DOF
  kSwingTwist,  // twist about twist_axis within [twist_min_rad, twist_max_rad], swing <= swing_max_rad
};

// Limits act on reference^-1 * local_rotation (reference is usually the rest rotation), so that
// ranges are "relative to rest". All angles in radians.
struct JointLimit {
  LimitType type = LimitType::kNone;
  glm::quat reference{1.0f, 0.0f, 0.0f, 0.0f};
  EulerOrder order = EulerOrder::XYZ;
  glm::vec3 min_rad{-std::numbers::pi_v<float>};
  glm::vec3 max_rad{std::numbers::pi_v<float>};
  glm::vec3 twist_axis{0.0f, 1.0f, 0.0f};  // joint-local, unit (the bone direction)
  float twist_min_rad = -std::numbers::pi_v<float>;
  float twist_max_rad = std::numbers::pi_v<float>;
  float swing_max_rad = std::numbers::pi_v<float>;
};

// The nearest rotation (per DOF, not globally) that satisfies the limit.
glm::quat applyLimit(const glm::quat& local_rotation, const JointLimit& limit);

// True when local_rotation satisfies the limit within tolerance_rad.
bool withinLimit(const glm::quat& local_rotation, const JointLimit& limit,
                 float tolerance_rad = 1e-4f);

// Swing-twist decomposition: q = swing * twist, twist about `axis` (unit).
void swingTwist(const glm::quat& q, const glm::vec3& axis, glm::quat& out_swing,
                glm::quat& out_twist);

}  // namespace anima::body
