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
  // Half-way quaternion from unnormalised inputs: (|a||b| + a.b, a x b), normalised once.
  const float r = std::sqrt(glm::dot(from, from) * glm::dot(to, to));
  if (!(r > 1e-24f)) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  const float d = glm::dot(from, to);
  if (d < -0.999999f * r) {
    // Antiparallel: any perpendicular axis works; pick the one least aligned with `from`.
    const glm::vec3 a = from * (1.0f / std::sqrt(glm::dot(from, from)));
    glm::vec3 axis = std::fabs(a.x) < 0.9f ? glm::cross(glm::vec3(1, 0, 0), a)
                                           : glm::cross(glm::vec3(0, 1, 0), a);
    axis = glm::normalize(axis);
    return glm::quat(0.0f, axis.x, axis.y, axis.z);
  }
  const glm::vec3 c = glm::cross(from, to);
  const float w = r + d;
  // |(w, c)|^2 = w^2 + |c|^2 = 2 r w (as |c|^2 + d^2 = r^2).
  const float s = 1.0f / std::sqrt(w * w + glm::dot(c, c));
  return glm::quat(w * s, c.x * s, c.y * s, c.z * s);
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
