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

// Rotation by at most max_rad along the same axis.
glm::quat clampAngle(const glm::quat& q_in, float max_rad) {
  const glm::quat q = alignHemisphere(q_in, glm::quat(1, 0, 0, 0));
  const float angle = rotationAngle(q);
  if (angle <= max_rad || angle < 1e-7f) return q;
  const glm::vec3 axis = glm::normalize(glm::vec3(q.x, q.y, q.z));
  return glm::angleAxis(max_rad, axis);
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

bool CcdJob::run() const {
  if (!validate()) return false;
  IkChain& c = *chain;
  const std::size_t n = c.local_rotations.size();
  glm::quat rot[kMaxChainJoints];
  glm::vec3 pos[kMaxChainJoints + 1];
  chainFk(c, rot, pos);
  float error = glm::length(pos[n] - target);
  int it = 0;
  for (; it < max_iterations && error > tolerance_m; ++it) {
    glm::vec3 end = pos[n];
    for (std::size_t k = n; k-- > 0;) {
      const glm::vec3 to_end = end - pos[k];
      const glm::vec3 to_target = target - pos[k];
      glm::quat dq = rotationBetween(to_end, to_target);  // identity when either is ~zero
      if (max_step_rad < 3.14159f) dq = clampAngle(dq, max_step_rad);
      const glm::quat parent = k == 0 ? c.base_rotation : rot[k - 1];
      const glm::quat old_local = c.local_rotations[k];
      glm::quat local = applyModelRotation(parent, old_local, dq);
      glm::quat applied = dq;
      if (!c.limits.empty()) {
        local = applyLimit(local, c.limits[k]);
        // The rotation actually applied (after the limit), to move the end effector.
        applied = safeNormalize(parent * local * glm::conjugate(parent * old_local));
      }
      c.local_rotations[k] = local;
      end = pos[k] + applied * to_end;
    }
    chainFk(c, rot, pos);
    error = glm::length(pos[n] - target);
  }
  if (out != nullptr) {
    out->error_m = error;
    out->iterations = it;
  }
  return true;
}

}  // namespace anima::body
