// TRS transforms and shortest-arc rotations (Shoemake 1985, "Animating rotation with quaternion
// curves", for the quaternion algebra).
#include "body/transform.h"

#include <cmath>

namespace anima::body {

glm::mat4 toMatrix(const Transform& t) {
  const glm::mat3 r = glm::mat3_cast(t.rotation);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(r[0] * t.scale.x, 0.0f);
  m[1] = glm::vec4(r[1] * t.scale.y, 0.0f);
  m[2] = glm::vec4(r[2] * t.scale.z, 0.0f);
  m[3] = glm::vec4(t.translation, 1.0f);
  return m;
}

Transform compose(const Transform& parent, const Transform& child) {
  Transform out;
  out.rotation = parent.rotation * child.rotation;
  out.scale = parent.scale * child.scale;
  out.translation = parent.translation + parent.rotation * (parent.scale * child.translation);
  return out;
}

Transform inverse(const Transform& t) {
  Transform out;
  out.rotation = glm::conjugate(t.rotation);
  out.scale = 1.0f / t.scale;
  out.translation = out.scale * (out.rotation * -t.translation);
  return out;
}

glm::vec3 transformPoint(const Transform& t, const glm::vec3& p) {
  return t.translation + t.rotation * (t.scale * p);
}

glm::quat rotationBetween(const glm::vec3& from, const glm::vec3& to) {
  const float lf = glm::length(from);
  const float lt = glm::length(to);
  if (!(lf > 1e-12f) || !(lt > 1e-12f)) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  const glm::vec3 a = from / lf;
  const glm::vec3 b = to / lt;
  const float d = glm::dot(a, b);
  if (d < -0.999999f) {
    // Antiparallel: any perpendicular axis works; pick the one least aligned with a.
    glm::vec3 axis = std::fabs(a.x) < 0.9f ? glm::cross(glm::vec3(1, 0, 0), a)
                                           : glm::cross(glm::vec3(0, 1, 0), a);
    axis = glm::normalize(axis);
    return glm::quat(0.0f, axis.x, axis.y, axis.z);
  }
  const glm::vec3 c = glm::cross(a, b);
  // Half-way quaternion: (1 + d, c) normalised.
  return glm::normalize(glm::quat(1.0f + d, c.x, c.y, c.z));
}

glm::quat safeNormalize(const glm::quat& q) {
  const float len2 = glm::dot(q, q);
  if (!(len2 > 1e-20f) || !std::isfinite(len2)) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  return q * (1.0f / std::sqrt(len2));
}

float rotationAngle(const glm::quat& q) {
  const float w = std::fabs(q.w);
  const float v = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  return 2.0f * std::atan2(v, w);
}

}  // namespace anima::body
