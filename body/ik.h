// Inverse kinematics: analytic two-bone, CCD and Jacobian damped least squares chains.
//
// All positions are in model space, metres; rotations are unit quaternions. Jobs never allocate
// and never produce NaN: degenerate inputs (target at the root, zero-length bones, colinear
// pole) give a finite, best-effort answer. Gaze (look-at) chains are in gaze.h.
#pragma once

#include <cstdint>
#include <span>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "body/joint_limits.h"

namespace anima::body {

// ---- Analytic two-bone IK (arm: shoulder-elbow-wrist; leg: hip-knee-ankle) ----

struct TwoBoneIKResult {
  // Model-space rotations about the start / mid joint pivots. Apply the mid one first
  // (mid model rotation M_mid' = start_correction * mid_correction * M_mid), e.g. with
  // applyModelRotation() on mid then start.
  glm::quat start_correction{1.0f, 0.0f, 0.0f, 0.0f};
  glm::quat mid_correction{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 end{0.0f};   // end joint position after the corrections, model space
  bool reached = false;  // |end - target| within 1 mm (with weight01 = 1)
};

struct TwoBoneIKJob {
  glm::vec3 start{0.0f}, mid{0.0f}, end{0.0f};  // current joint positions, model space
  glm::vec3 target{0.0f};                       // where `end` should go, model space
  glm::vec3 pole{0.0f, 0.0f, 1.0f};  // model-space point the mid joint bends towards (swivel)
  float weight01 = 1.0f;             // 0 = no change, 1 = full solve
  TwoBoneIKResult* out = nullptr;

  bool validate() const;  // out set, inputs finite, weight in [0, 1]
  bool run() const;
};

// ---- Chains for CCD: joint i+1 hangs off joint i ----

// p_0 = base_position, R_0 = base_rotation * local_rotations[0];
// p_{i+1} = p_i + R_i * offsets[i], R_{i+1} = R_i * local_rotations[i+1]; the end effector is
// p_n (n = number of joints). Scale is assumed folded into offsets.
struct IkChain {
  glm::vec3 base_position{0.0f};                  // model-space position of joint 0
  glm::quat base_rotation{1.0f, 0.0f, 0.0f, 0.0f};  // model-space rotation of joint 0's parent
  std::span<glm::quat> local_rotations;   // in/out, one per joint, relative to the previous joint
  std::span<const glm::vec3> offsets;     // one per joint: next joint / end effector, joint frame
  std::span<const JointLimit> limits;     // empty, or one per joint
};

inline constexpr int kMaxChainJoints = 64;

// Model-space joint positions (n + 1 values, the last is the end effector).
bool chainPositions(const IkChain& chain, std::span<glm::vec3> out_positions);

struct IkResult {
  float error_m = 0.0f;  // |end effector - target| after the solve
  int iterations = 0;    // iterations run
};

// Cyclic coordinate descent: from the last joint to the first, rotate each joint so that the end
// effector points at the target, then clamp to its limit; repeat.
struct CcdJob {
  IkChain* chain = nullptr;
  glm::vec3 target{0.0f};
  int max_iterations = 10;
  float tolerance_m = 1e-4f;                   // stop when the end effector is this close
  float max_step_rad = 3.14159265f;            // damping: largest rotation per joint per step
  IkResult* out = nullptr;                     // optional

  bool validate() const;
  bool run() const;
};

// ---- Jacobian damped least squares (position target) ----

// One rotational degree of freedom: joint `joint` rotates by angles_rad[d] about its local axis
// `axis` (0 = X, 1 = Y, 2 = Z) within [min_rad, max_rad]. A joint's DOFs compose in list order:
// L_joint = rest_rotations[joint] * R_axis(first) * R_axis(second) * ...
struct Dof {
  std::uint8_t joint = 0;
  std::uint8_t axis = 0;
  float min_rad = -3.14159265f;
  float max_rad = 3.14159265f;
};

struct DofChain {
  glm::vec3 base_position{0.0f};
  glm::quat base_rotation{1.0f, 0.0f, 0.0f, 0.0f};
  std::span<const glm::quat> rest_rotations;  // one per joint
  std::span<const glm::vec3> offsets;         // one per joint, as in IkChain
  std::span<const Dof> dofs;                  // sorted by joint
  std::span<float> angles_rad;                // in/out, one per DOF
};

inline constexpr int kMaxDofs = 32;

// Local rotation of every joint from the chain's angles.
bool dofRotations(const DofChain& chain, std::span<glm::quat> out_local);
// End effector position, model space.
glm::vec3 dofEndEffector(const DofChain& chain);

// Buss 2004 DLS: dtheta = J^T (J J^T + lambda^2 I)^-1 e, clamped per step and to each DOF's range.
struct JacobianIkJob {
  DofChain* chain = nullptr;
  glm::vec3 target{0.0f};
  int max_iterations = 10;
  float damping_m = 0.05f;      // lambda, metres
  float tolerance_m = 1e-4f;
  float max_step_rad = 0.5f;    // largest change of one angle per iteration
  IkResult* out = nullptr;      // optional

  bool validate() const;
  bool run() const;
};

// ---- Applying model-space corrections to a local pose ----

// Rotates joint by `model_rotation` about its pivot, in model space: given the model rotation of
// the joint's parent and the joint's local rotation, returns the new local rotation
// conj(parent) * model_rotation * parent * local.
glm::quat applyModelRotation(const glm::quat& parent_model_rotation, const glm::quat& local_rotation,
                             const glm::quat& model_rotation);

}  // namespace anima::body
