#include "realizer/frame/motion_filter.h"

#include <algorithm>
#include <cmath>

namespace anima::realizer {
namespace {

// Caps the length of v at limit (limit <= 0: unbounded).
glm::vec3 capped(const glm::vec3& v, float limit) {
  if (limit <= 0.0f) return v;
  const float len = glm::length(v);
  return len > limit ? v * (limit / len) : v;
}

template <class V>
V plan(const V& error, const V& velocity, float max_step, float max_accel) {
  const float distance = glm::length(error);
  V wanted = error;
  // The speed from which the acceleration bound still stops at the target.
  if (max_accel > 0.0f) wanted = capped(wanted, std::max(std::sqrt(2.0f * max_accel * distance), max_accel));
  wanted = capped(wanted, max_step);
  return velocity + capped(wanted - velocity, max_accel);
}

}  // namespace

glm::vec3 rotationVector(const glm::quat& q_in) {
  glm::quat q = q_in.w < 0.0f ? -q_in : q_in;
  const glm::vec3 axis(q.x, q.y, q.z);
  const float s = glm::length(axis);
  if (s < 1e-9f) return glm::vec3(0.0f);
  const float angle = 2.0f * std::atan2(s, q.w);
  return axis * (angle / s);
}

glm::quat fromRotationVector(const glm::vec3& v) {
  const float angle = glm::length(v);
  if (angle < 1e-9f) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  return glm::angleAxis(angle, v / angle);
}

glm::quat trackStep(TrackedRotation& s, const glm::quat& target, const MotionBounds& b) {
  if (!s.started) {
    s.current = glm::normalize(target);
    s.velocity = glm::vec3(0.0f);
    s.started = true;
    return s.current;
  }
  const glm::vec3 error = rotationVector(target * glm::conjugate(s.current));
  s.velocity = plan(error, s.velocity, b.max_step_rad, b.max_accel_rad);
  s.current = glm::normalize(fromRotationVector(s.velocity) * s.current);
  return s.current;
}

glm::vec3 trackStep(TrackedVector& s, const glm::vec3& target, float max_step, float max_accel) {
  if (!s.started) {
    s.current = target;
    s.velocity = glm::vec3(0.0f);
    s.started = true;
    return s.current;
  }
  s.velocity = plan(target - s.current, s.velocity, max_step, max_accel);
  s.current += s.velocity;
  return s.current;
}

}  // namespace anima::realizer
