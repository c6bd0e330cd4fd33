// Jacobian IK by damped least squares (Buss 2004, "Introduction to inverse kinematics with
// Jacobian transpose, pseudoinverse and damped least squares methods"; Wampler 1986,
// Nakamura & Hanafusa 1986): dtheta = J^T (J J^T + lambda^2 I)^-1 e, position rows only, so the
// solve is one symmetric 3x3 system per iteration; steps backtrack (halve) when the error grows.
#include <cmath>

#include "body/ik.h"
#include "body/transform.h"

namespace anima::body {

namespace {

bool finite3(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

glm::quat axisRotation(int axis, float angle) {
  const float h = 0.5f * angle;
  glm::quat q(std::cos(h), 0.0f, 0.0f, 0.0f);
  q[axis] = std::sin(h);
  return q;
}

const glm::vec3 kAxes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

// FK over the DOF chain: world axis and pivot of every DOF, end effector position.
glm::vec3 dofFk(const DofChain& c, glm::vec3* axes, glm::vec3* pivots, glm::quat* locals) {
  const std::size_t nj = c.rest_rotations.size();
  const std::size_t nd = c.dofs.size();
  glm::quat r = c.base_rotation;
  glm::vec3 p = c.base_position;
  std::size_t d = 0;
  for (std::size_t j = 0; j < nj; ++j) {
    r = r * c.rest_rotations[j];
    glm::quat local = c.rest_rotations[j];
    for (; d < nd && c.dofs[d].joint == j; ++d) {
      const int a = c.dofs[d].axis;
      if (axes != nullptr) {
        axes[d] = r * kAxes[a];
        pivots[d] = p;
      }
      const glm::quat q = axisRotation(a, c.angles_rad[d]);
      r = r * q;
      local = local * q;
    }
    if (locals != nullptr) locals[j] = local;
    p = p + r * c.offsets[j];
  }
  return p;
}

bool validDofChain(const DofChain& c) {
  const std::size_t nj = c.rest_rotations.size();
  if (nj == 0 || c.offsets.size() != nj || c.dofs.empty() ||
      c.dofs.size() > static_cast<std::size_t>(kMaxDofs) || c.angles_rad.size() != c.dofs.size()) {
    return false;
  }
  for (std::size_t d = 0; d < c.dofs.size(); ++d) {
    const Dof& f = c.dofs[d];
    if (f.joint >= nj || f.axis > 2 || !(f.min_rad <= f.max_rad)) return false;
    if (d > 0 && f.joint < c.dofs[d - 1].joint) return false;
    if (!std::isfinite(c.angles_rad[d])) return false;
  }
  return finite3(c.base_position);
}

}  // namespace

bool dofRotations(const DofChain& chain, std::span<glm::quat> out_local) {
  if (!validDofChain(chain) || out_local.size() != chain.rest_rotations.size()) return false;
  dofFk(chain, nullptr, nullptr, out_local.data());
  return true;
}

glm::vec3 dofEndEffector(const DofChain& chain) { return dofFk(chain, nullptr, nullptr, nullptr); }

bool JacobianIkJob::validate() const {
  return chain != nullptr && validDofChain(*chain) && finite3(target) && max_iterations >= 0 &&
         damping_m > 0.0f && tolerance_m >= 0.0f && max_step_rad > 0.0f;
}

bool JacobianIkJob::run() const {
  if (!validate()) return false;
  DofChain& c = *chain;
  const std::size_t nd = c.dofs.size();
  glm::vec3 axes[kMaxDofs], pivots[kMaxDofs], cols[kMaxDofs];
  float delta[kMaxDofs];
  const float lambda2 = damping_m * damping_m;
  // Clamp the error vector as Buss suggests, so far targets do not produce huge steps.
  const float max_error = 5.0f * damping_m;

  glm::vec3 end = dofFk(c, axes, pivots, nullptr);
  float error = glm::length(target - end);
  int it = 0;
  for (; it < max_iterations && error > tolerance_m; ++it) {
    glm::vec3 e = target - end;
    if (error > max_error) e *= max_error / error;
    // J columns and A = J J^T + lambda^2 I (symmetric).
    float a00 = lambda2, a01 = 0, a02 = 0, a11 = lambda2, a12 = 0, a22 = lambda2;
    for (std::size_t d = 0; d < nd; ++d) {
      const glm::vec3 j = glm::cross(axes[d], end - pivots[d]);
      cols[d] = j;
      a00 += j.x * j.x; a01 += j.x * j.y; a02 += j.x * j.z;
      a11 += j.y * j.y; a12 += j.y * j.z; a22 += j.z * j.z;
    }
    // f = A^-1 e by the adjugate (A is positive definite, det >= lambda^6 > 0).
    const float c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a02 * a11;
    const float c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12, c22 = a00 * a11 - a01 * a01;
    const float det = a00 * c00 + a01 * c01 + a02 * c02;
    if (!(det > 0.0f) || !std::isfinite(det)) break;
    const float inv = 1.0f / det;
    const glm::vec3 f((c00 * e.x + c01 * e.y + c02 * e.z) * inv,
                      (c01 * e.x + c11 * e.y + c12 * e.z) * inv,
                      (c02 * e.x + c12 * e.y + c22 * e.z) * inv);
    float largest = 0.0f;
    for (std::size_t d = 0; d < nd; ++d) {
      delta[d] = glm::dot(cols[d], f);
      largest = glm::max(largest, std::fabs(delta[d]));
    }
    // Step with backtracking: near singular poses a full DLS step can overshoot (and, against a
    // limit, cycle); halve it until the error does not grow.
    float scale = largest > max_step_rad ? max_step_rad / largest : 1.0f;
    float saved[kMaxDofs];
    for (std::size_t d = 0; d < nd; ++d) saved[d] = c.angles_rad[d];
    for (int attempt = 0;; ++attempt) {
      for (std::size_t d = 0; d < nd; ++d) {
        c.angles_rad[d] = glm::clamp(saved[d] + delta[d] * scale, c.dofs[d].min_rad, c.dofs[d].max_rad);
      }
      const glm::vec3 trial = dofFk(c, axes, pivots, nullptr);
      const float trial_error = glm::length(target - trial);
      if (trial_error <= error || attempt == 4) {
        end = trial;
        error = trial_error;
        break;
      }
      scale *= 0.5f;
    }
  }
  if (out != nullptr) {
    out->error_m = error;
    out->iterations = it;
  }
  return true;
}

}  // namespace anima::body
