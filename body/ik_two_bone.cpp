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

// Unit quaternion (c, axis * s) / |(c, s)| for a rotation about unit `axis` whose half-angle has
// cosine and sine proportional to c and s (c = r (1 + cos angle), s = r sin angle for some scale
// r > 0). Within ~1e-5 rad of a half turn both vanish into rounding: pi about the axis.
glm::quat halfAngleQuat(float c, float s, const glm::vec3& axis, float r) {
  const float len2 = c * c + s * s;
  if (!(len2 > 1e-10f * r * r)) return glm::quat(0.0f, axis.x, axis.y, axis.z);
  const float k = 1.0f / std::sqrt(len2);
  return glm::quat(c * k, axis.x * (s * k), axis.y * (s * k), axis.z * (s * k));
}

// v rotated by unit q (Rodrigues form: v + 2w (q x v) + 2 q x (q x v)).
glm::vec3 rotate(const glm::quat& q, const glm::vec3& v) {
  const glm::vec3 u(q.x, q.y, q.z);
  const glm::vec3 t = 2.0f * glm::cross(u, v);
  return v + q.w * t + glm::cross(u, t);
}

}  // namespace

bool TwoBoneIKJob::validate() const {
  return out != nullptr && finite3(start) && finite3(mid) && finite3(end) && finite3(target) &&
         finite3(pole) && weight01 >= 0.0f && weight01 <= 1.0f;
}

// Every angle is handled through its cosine and sine (dot and cross products), every rotation as
// a half-angle quaternion built from them: five square roots, one per length and normalisation,
// and no trigonometric call.
bool TwoBoneIKJob::run() const {
  if (!validate()) return false;
  const glm::quat identity(1.0f, 0.0f, 0.0f, 0.0f);
  const glm::vec3 ab = mid - start, bc = end - mid;
  const float l1s = glm::dot(ab, ab), l2s = glm::dot(bc, bc);
  const float l1 = std::sqrt(l1s), l2 = std::sqrt(l2s);
  const glm::vec3 at = target - start;
  const float dist = std::sqrt(glm::dot(at, at));
  constexpr float kEps = 1e-6f;

  glm::quat q_mid = identity;
  glm::vec3 ac1 = end - start;  // start -> end after the mid correction
  float ac1_len = 0.0f;         // |ac1|, when known without a square root
  glm::vec3 n(0.0f);            // unit bend plane normal, when the bones have length
  if (l1 > kEps && l2 > kEps) {
    // Bend plane normal: the current bend, else the pole, else anything perpendicular.
    n = glm::cross(ab, bc);
    float nn = glm::dot(n, n);
    if (nn < 1e-12f * l1s * l2s) {
      n = glm::cross(ab, pole - start);
      nn = glm::dot(n, n);
      if (nn < 1e-12f * l1s) {
        n = glm::cross(ab, std::fabs(ab.x) < 0.9f * l1 ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0));
        nn = glm::dot(n, n);
      }
    }
    n *= 1.0f / std::sqrt(nn);
    const float inv_l1 = 1.0f / l1;
    const glm::vec3 u = ab * inv_l1;
    const glm::vec3 side = glm::cross(n, u);  // unit, in the bend plane, perpendicular to u
    // Desired start-end distance, clamped to what the bones can span.
    const float d = glm::clamp(dist, std::fabs(l1 - l2), l1 + l2);
    // Interior angle at mid: cos = (l1^2 + l2^2 - d^2) / (2 l1 l2); the forearm direction makes
    // the exterior angle phi with u, cos phi = -cos(interior).
    const float cos_phi = glm::clamp((d * d - l1s - l2s) * (0.5f * inv_l1 / l2), -1.0f, 1.0f);
    const float sin_phi = std::sqrt(glm::max(0.0f, 1.0f - cos_phi * cos_phi));
    // Keep the current bend side: the forearm turns about n away from u.
    const glm::vec3 v_new = u * cos_phi + side * sin_phi;
    // Current forearm angle phi0 in the plane, scaled by l2: (cos, sin) = (c0, s0) / l2. The mid
    // correction turns by phi - phi0 about n; its half-angle quaternion is (l2 + cos, sin) with
    // cos, sin of phi - phi0 scaled by l2.
    const float c0 = glm::dot(u, bc), s0 = glm::dot(side, bc);
    const float cd = cos_phi * c0 + sin_phi * s0, sd = sin_phi * c0 - cos_phi * s0;
    q_mid = halfAngleQuat(l2 + cd, sd, n, l2);
    ac1 = ab + v_new * l2;
    ac1_len = d;
  }

  // Swing start so that start->end points at the target (keep direction if target at root).
  glm::quat q_swing = identity;
  glm::vec3 dir(0.0f);
  const float ac1_len2 = glm::dot(ac1, ac1);
  if (dist > kEps && ac1_len2 > kEps * kEps) {
    dir = at * (1.0f / dist);
    if (ac1_len <= 0.0f) ac1_len = std::sqrt(ac1_len2);
    const float r = ac1_len * dist, c = glm::dot(ac1, at);
    if (c < -0.99999f * r && ac1_len > 0.0f && n != glm::vec3(0.0f)) {
      q_swing = glm::quat(0.0f, n.x, n.y, n.z);  // opposite: pi about the bend normal
    } else {
      q_swing = rotationBetween(ac1, at);
    }
  } else if (dist > kEps) {
    dir = at * (1.0f / dist);
  } else if (ac1_len2 > kEps * kEps) {
    dir = ac1 * (1.0f / std::sqrt(ac1_len2));
  }

  // Swivel about the start-target axis so that mid lies in the plane of start, target and pole.
  glm::quat q_swivel = identity;
  if (glm::dot(dir, dir) > 0.5f) {
    const glm::vec3 b2 = rotate(q_swing, ab);
    const glm::vec3 pb = b2 - dir * glm::dot(b2, dir);
    const glm::vec3 pp0 = pole - start;
    const glm::vec3 pp = pp0 - dir * glm::dot(pp0, dir);
    const float pb2 = glm::dot(pb, pb), pp2 = glm::dot(pp, pp);
    if (pb2 > 1e-12f && pp2 > 1e-12f) {
      // pb, pp are perpendicular to dir: the swivel's cosine and sine, scaled by |pb||pp|.
      const float r = std::sqrt(pb2 * pp2);
      q_swivel = halfAngleQuat(r + glm::dot(pb, pp), glm::dot(glm::cross(pb, pp), dir), dir, r);
    }
  }

  glm::quat q_start = q_swivel * q_swing;
  if (weight01 < 1.0f) {
    q_start = safeNormalize(glm::slerp(identity, alignHemisphere(q_start, identity), weight01));
    q_mid = safeNormalize(glm::slerp(identity, alignHemisphere(q_mid, identity), weight01));
  }
  out->start_correction = q_start;
  out->mid_correction = q_mid;
  out->end = start + rotate(q_start, ab + rotate(q_mid, bc));
  const glm::vec3 miss = out->end - target;
  out->reached = glm::dot(miss, miss) <= 1e-6f;
  return true;
}

glm::quat applyModelRotation(const glm::quat& parent_model_rotation, const glm::quat& local_rotation,
                             const glm::quat& model_rotation) {
  return safeNormalize(glm::conjugate(parent_model_rotation) * model_rotation *
                       parent_model_rotation * local_rotation);
}

}  // namespace anima::body
