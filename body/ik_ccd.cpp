// Cyclic coordinate descent IK (Wang & Chen 1991; Welman 1993, "Inverse kinematics and geometric
// constraints for articulated figure manipulation", ch. 4), with per-joint limits and a
// per-step rotation clamp.
#include <cmath>

#include "body/ik.h"
#include "body/transform.h"

namespace anima::body {

namespace {

bool finite3(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool validChain(const IkChain& c) {
  const std::size_t n = c.local_rotations.size();
  return n > 0 && n <= static_cast<std::size_t>(kMaxChainJoints) && c.offsets.size() == n &&
         (c.limits.empty() || c.limits.size() == n) && finite3(c.base_position);
}

// Model rotations R_i and positions p_0..p_n.
void chainFk(const IkChain& c, glm::quat* rot, glm::vec3* pos) {
  const std::size_t n = c.local_rotations.size();
  glm::quat r = c.base_rotation;
  glm::vec3 p = c.base_position;
  for (std::size_t i = 0; i < n; ++i) {
    r = r * c.local_rotations[i];
    rot[i] = r;
    pos[i] = p;
    p = p + r * c.offsets[i];
  }
  pos[n] = p;
}

// v rotated by unit q (Rodrigues form).
inline glm::vec3 rotate(const glm::quat& q, const glm::vec3& v) {
  const glm::vec3 u(q.x, q.y, q.z);
  const glm::vec3 t = 2.0f * glm::cross(u, v);
  return v + q.w * t + glm::cross(u, t);
}

// Shortest arc from a to b (unnormalised) into out_q, limited to a rotation whose half-angle
// cosine is at least cos_half_max (sin_half_max its sine). False, and no rotation, when a or b is
// ~zero or they are already aligned (within ~1e-7 rad). No trigonometric call:
// (|a||b| + a.b, a x b) normalised.
inline bool stepRotation(const glm::vec3& a, const glm::vec3& b, float cos_half_max,
                         float sin_half_max, glm::quat& out_q) {
  const float r = std::sqrt(glm::dot(a, a) * glm::dot(b, b));
  if (!(r > 1e-24f)) return false;
  const float d = glm::dot(a, b);
  const glm::vec3 c = glm::cross(a, b);
  const float c2 = glm::dot(c, c);
  if (d > 0.0f && c2 <= 1e-14f * r * r) return false;
  glm::quat q;
  if (d < -0.999999f * r) {
    q = rotationBetween(a, b);  // half turn about some perpendicular
  } else {
    const float w = r + d;
    const float k = 1.0f / std::sqrt(w * w + c2);
    q = glm::quat(w * k, c.x * k, c.y * k, c.z * k);
  }
  if (q.w < cos_half_max) {
    const float s = sin_half_max / std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
    q = glm::quat(cos_half_max, q.x * s, q.y * s, q.z * s);
  }
  out_q = q;
  return true;
}

}  // namespace

bool chainPositions(const IkChain& chain, std::span<glm::vec3> out_positions) {
  if (!validChain(chain) || out_positions.size() != chain.local_rotations.size() + 1) return false;
  glm::quat rot[kMaxChainJoints];
  chainFk(chain, rot, out_positions.data());
  return true;
}

bool CcdJob::validate() const {
  return chain != nullptr && validChain(*chain) && finite3(target) && max_iterations >= 0 &&
         tolerance_m >= 0.0f && max_step_rad > 0.0f;
}

// Without limits, each joint step costs one shortest arc (two square roots) and two quaternion
// products: the new model rotation is dq * R_k, the new local rotation conj(R_{k-1}) * dq * R_k, and
// the end effector moves with dq about p_k; upstream joints are untouched within a sweep, so FK runs
// once per sweep (which also renormalises the local rotations).
bool CcdJob::run() const {
  if (!validate()) return false;
  IkChain& c = *chain;
  const std::size_t n = c.local_rotations.size();
  glm::quat rot[kMaxChainJoints];
  glm::vec3 pos[kMaxChainJoints + 1];
  chainFk(c, rot, pos);
  const bool clamp = max_step_rad < 3.14159f;
  const float cos_half_max = clamp ? std::cos(0.5f * max_step_rad) : -1.0f;
  const float sin_half_max = clamp ? std::sin(0.5f * max_step_rad) : 0.0f;
  const bool limited = !c.limits.empty();
  const float tol2 = tolerance_m * tolerance_m;
  glm::vec3 miss = pos[n] - target;
  float error2 = glm::dot(miss, miss);
  int it = 0;
  for (; it < max_iterations && error2 > tol2; ++it) {
    glm::vec3 end = pos[n];
    for (std::size_t k = n; k-- > 0;) {
      const glm::vec3 to_end = end - pos[k];
      glm::quat dq(1.0f, 0.0f, 0.0f, 0.0f);
      if (!stepRotation(to_end, target - pos[k], cos_half_max, sin_half_max, dq) && !limited) continue;
      const glm::quat parent = k == 0 ? c.base_rotation : rot[k - 1];
      glm::quat applied = dq;
      if (!limited) {
        rot[k] = dq * rot[k];
        c.local_rotations[k] = glm::conjugate(parent) * rot[k];
      } else {
        const glm::quat old_local = c.local_rotations[k];
        const glm::quat local = applyLimit(applyModelRotation(parent, old_local, dq), c.limits[k]);
        // The rotation actually applied (after the limit), to move the end effector.
        applied = safeNormalize(parent * local * glm::conjugate(parent * old_local));
        c.local_rotations[k] = local;
      }
      end = pos[k] + rotate(applied, to_end);
    }
    if (!limited) {
      for (std::size_t k = 0; k < n; ++k) c.local_rotations[k] = safeNormalize(c.local_rotations[k]);
    }
    chainFk(c, rot, pos);
    miss = pos[n] - target;
    error2 = glm::dot(miss, miss);
  }
  if (out != nullptr) {
    out->error_m = std::sqrt(error2);
    out->iterations = it;
  }
  return true;
}

}  // namespace anima::body
