// Dual quaternion algebra (Kavan, Collins, Zara, O'Sullivan 2008, "Geometric skinning with
// approximate dual quaternion blending", ACM TOG 27(4) 105, section 3).
#include "body/dual_quat.h"

#include <cmath>

#include "body/transform.h"

namespace anima::body {

DualQuat DualQuat::fromRigid(const glm::quat& rotation, const glm::vec3& translation) {
  DualQuat out;
  out.real = rotation;
  out.dual = glm::quat(0.0f, translation.x, translation.y, translation.z) * rotation * 0.5f;
  return out;
}

DualQuat DualQuat::fromMatrix(const glm::mat4& m) {
  glm::mat3 r(m);
  r[0] = glm::normalize(r[0]);
  r[1] = glm::normalize(r[1] - r[0] * glm::dot(r[0], r[1]));
  r[2] = glm::cross(r[0], r[1]);
  return fromRigid(glm::normalize(glm::quat_cast(r)), glm::vec3(m[3]));
}

DualQuat operator*(const DualQuat& a, const DualQuat& b) {
  DualQuat out;
  out.real = a.real * b.real;
  out.dual = a.real * b.dual + a.dual * b.real;
  return out;
}

DualQuat operator*(const DualQuat& a, float s) {
  DualQuat out;
  out.real = a.real * s;
  out.dual = a.dual * s;
  return out;
}

DualQuat operator+(const DualQuat& a, const DualQuat& b) {
  DualQuat out;
  out.real = a.real + b.real;
  out.dual = a.dual + b.dual;
  return out;
}

DualQuat normalize(const DualQuat& dq) {
  const float len2 = glm::dot(dq.real, dq.real);
  if (!(len2 > 1e-20f)) return DualQuat{};
  return dq * (1.0f / std::sqrt(len2));
}

glm::vec3 translationOf(const DualQuat& dq) {
  const glm::quat t = dq.dual * glm::conjugate(dq.real) * 2.0f;
  return {t.x, t.y, t.z};
}

glm::vec3 transformVector(const DualQuat& dq, const glm::vec3& v) { return dq.real * v; }

glm::vec3 transformPoint(const DualQuat& dq, const glm::vec3& p) {
  return dq.real * p + translationOf(dq);
}

glm::mat4 toMatrix(const DualQuat& dq) {
  Transform t;
  t.rotation = dq.real;
  t.translation = translationOf(dq);
  return toMatrix(t);
}

}  // namespace anima::body
