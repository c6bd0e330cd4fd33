// Analytic two-bone IK: law of cosines for the mid angle, shortest-arc swing of the chain onto
// the target, swivel about the start-target axis towards the pole (as in ozz-animation's
// IKTwoBoneJob and Unreal's TwoBoneIK). No trigonometric calls: half-angle quaternions from dots.
#include <cmath>

#include "body/ik.h"
#include "body/transform.h"

namespace anima::body {

namespace {

bool finite3(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Any unit vector perpendicular to v (|v| > 0).
glm::vec3 perpendicular(const glm::vec3& v) {
  const glm::vec3 a = std::fabs(v.x) < 0.9f * glm::length(v) ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(glm::cross(v, a));
}

// Rotation taking `from` onto `to`, both perpendicular to unit `axis`; pi about axis if opposite.
glm::quat rotationInPlane(const glm::vec3& from, const glm::vec3& to, const glm::vec3& axis) {
  const float lf = glm::length(from), lt = glm::length(to);
  if (!(lf > 1e-9f) || !(lt > 1e-9f)) return glm::quat(1, 0, 0, 0);
  const float d = glm::dot(from, to) / (lf * lt);
  if (d < -0.99999f) return glm::quat(0.0f, axis.x, axis.y, axis.z);
  return rotationBetween(from, to);
}

}  // namespace

bool TwoBoneIKJob::validate() const {
  return out != nullptr && finite3(start) && finite3(mid) && finite3(end) && finite3(target) &&
         finite3(pole) && weight01 >= 0.0f && weight01 <= 1.0f;
}

bool TwoBoneIKJob::run() const {
  if (!validate()) return false;
  const glm::quat identity(1.0f, 0.0f, 0.0f, 0.0f);
  const glm::vec3 ab = mid - start, bc = end - mid;
  const float l1 = glm::length(ab), l2 = glm::length(bc);
  const glm::vec3 at = target - start;
  const float dist = glm::length(at);
  constexpr float kEps = 1e-6f;

  glm::quat q_mid = identity;
  glm::vec3 ac1 = end - start;  // start -> end after the mid correction
  if (l1 > kEps && l2 > kEps) {
    const glm::vec3 u = ab / l1;
    // Bend plane normal: the current bend, else the pole, else anything perpendicular.
    glm::vec3 n = glm::cross(ab, bc);
    if (glm::dot(n, n) < 1e-12f * l1 * l1 * l2 * l2) n = glm::cross(ab, pole - start);
    if (glm::dot(n, n) < 1e-12f * l1 * l1) n = perpendicular(u);
    n = glm::normalize(n);
    // Desired start-end distance, clamped to what the bones can span.
    const float d = glm::clamp(dist, std::fabs(l1 - l2), l1 + l2);
    // Interior angle at mid: cos = (l1^2 + l2^2 - d^2) / (2 l1 l2); the forearm direction makes
    // the exterior angle phi with u, cos phi = -cos(interior).
    const float cos_phi = glm::clamp(-(l1 * l1 + l2 * l2 - d * d) / (2.0f * l1 * l2), -1.0f, 1.0f);
    const float sin_phi = std::sqrt(glm::max(0.0f, 1.0f - cos_phi * cos_phi));
    // Keep the current bend side: the forearm turns about n away from u.
    const glm::vec3 v_new = u * cos_phi + glm::cross(n, u) * sin_phi;
    q_mid = rotationInPlane(bc, v_new, n);
    ac1 = ab + v_new * l2;
  }

  // Swing start so that start->end points at the target (keep direction if target at root).
  glm::quat q_swing = identity;
  glm::vec3 dir = dist > kEps ? at / dist : glm::vec3(0.0f);
  if (dist > kEps && glm::dot(ac1, ac1) > kEps * kEps) {
    q_swing = rotationBetween(ac1, at);
  } else if (glm::dot(ac1, ac1) > kEps * kEps) {
    dir = glm::normalize(ac1);
  }

  // Swivel about the start-target axis so that mid lies in the plane of start, target and pole.
  glm::quat q_swivel = identity;
  if (glm::dot(dir, dir) > 0.5f) {
    const glm::vec3 b2 = q_swing * ab;
    const glm::vec3 pb = b2 - dir * glm::dot(b2, dir);
    const glm::vec3 pp0 = pole - start;
    const glm::vec3 pp = pp0 - dir * glm::dot(pp0, dir);
    if (glm::dot(pb, pb) > 1e-12f && glm::dot(pp, pp) > 1e-12f) q_swivel = rotationInPlane(pb, pp, dir);
  }

  glm::quat q_start = q_swivel * q_swing;
  if (weight01 < 1.0f) {
    q_start = safeNormalize(glm::slerp(identity, alignHemisphere(q_start, identity), weight01));
    q_mid = safeNormalize(glm::slerp(identity, alignHemisphere(q_mid, identity), weight01));
  }
  out->start_correction = q_start;
  out->mid_correction = q_mid;
  out->end = start + q_start * (ab + q_mid * bc);
  out->reached = glm::length(out->end - target) <= 1e-3f;
  return true;
}

glm::quat applyModelRotation(const glm::quat& parent_model_rotation, const glm::quat& local_rotation,
                             const glm::quat& model_rotation) {
  return safeNormalize(glm::conjugate(parent_model_rotation) * model_rotation *
                       parent_model_rotation * local_rotation);
}

}  // namespace anima::body
