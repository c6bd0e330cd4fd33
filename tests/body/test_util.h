// Shared helpers for the body tests.
#pragma once

#include <cmath>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace anima::body::test {

// Angle between two rotations, radians (q and -q are the same rotation).
inline float rotationDistance(const glm::quat& a, const glm::quat& b) {
  const float d = std::fabs(glm::dot(glm::normalize(a), glm::normalize(b)));
  return 2.0f * std::acos(glm::min(d, 1.0f));
}

inline bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
inline bool finite(const glm::quat& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}

inline float deg(float d) { return d * 3.14159265358979f / 180.0f; }

}  // namespace anima::body::test
