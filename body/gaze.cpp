// Distributed look-at: each chain joint takes a weighted share of the aim rotation still missing
// (the scheme of ozz-animation's look-at sample, IKAimJob per joint, and of SmartBody's gaze
// controller), then the eyes aim exactly. The aim origin is offset from each joint's pivot, so the
// rotation that aims it is solved analytically as in ozz's IKAimJob: the point of the aim ray at
// the target's distance from the pivot is rotated onto the target (one shortest arc, no fixed
// point). Weights blend by normalised lerp from the identity (as IKAimJob), limits compare
// half-angle cosines; the only trigonometric call is one cosine per joint whose limit is below pi.
#include "body/gaze.h"

#include <cmath>

#include "body/transform.h"

namespace anima::body {

namespace {

bool finite3(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Rotation of an affine matrix with (possibly scaled) orthogonal columns. Unscaled columns (the
// usual rig) skip the three normalisations and the final one.
glm::quat rotationOf(const glm::mat4& m) {
  glm::mat3 r(m);
  const float s0 = glm::dot(r[0], r[0]), s1 = glm::dot(r[1], r[1]), s2 = glm::dot(r[2], r[2]);
  constexpr float kUnit = 1e-5f;
  if (std::fabs(s0 - 1.0f) < kUnit && std::fabs(s1 - 1.0f) < kUnit && std::fabs(s2 - 1.0f) < kUnit) {
    return glm::quat_cast(r);
  }
  r[0] *= 1.0f / std::sqrt(s0);
  r[1] *= 1.0f / std::sqrt(s1);
  r[2] *= 1.0f / std::sqrt(s2);
  return glm::normalize(glm::quat_cast(r));
}

// q / |q|, identity when q is ~zero (inline: this file's hot loop normalises often).
inline glm::quat unit(const glm::quat& q) {
  const float len2 = glm::dot(q, q);
  if (!(len2 > 1e-30f)) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  return q * (1.0f / std::sqrt(len2));
}

// v rotated by unit q (Rodrigues form).
inline glm::vec3 rotate(const glm::quat& q, const glm::vec3& v) {
  const glm::vec3 u(q.x, q.y, q.z);
  const glm::vec3 t = 2.0f * glm::cross(u, v);
  return v + q.w * t + glm::cross(u, t);
}

// Weighted share w in [0, 1] of the rotation h (any non-zero multiple of a unit quaternion with
// h.w >= 0, e.g. an unnormalised half-way quaternion): normalised lerp from the identity (shortest
// way), then at most max_rad about the same axis. One normalisation for both steps.
glm::quat shareAndLimit(const glm::quat& h_in, float w, float max_rad) {
  const glm::quat h = h_in.w < 0.0f ? -h_in : h_in;
  const float len2 = glm::dot(h, h);
  if (!(len2 > 1e-30f)) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  glm::quat q = h;
  if (w < 1.0f) q = glm::quat((1.0f - w) * std::sqrt(len2) + w * h.w, w * h.x, w * h.y, w * h.z);
  q = unit(q);
  if (max_rad < 3.14159265f) {
    const float c = std::cos(0.5f * glm::max(max_rad, 0.0f));
    if (q.w < c) {
      const float v2 = q.x * q.x + q.y * q.y + q.z * q.z;
      if (v2 > 1e-24f) {
        const float s = std::sqrt(glm::max(0.0f, 1.0f - c * c)) / std::sqrt(v2);
        q = glm::quat(c, q.x * s, q.y * s, q.z * s);
      }
    }
  }
  return q;
}

// Rotation about the pivot that makes the ray origin + t * forward (forward unit; both relative
// to the pivot) pass through `to_target` (relative to the pivot): the ray's point at the target's
// distance from the pivot is turned onto the target (ozz IKAimJob's offsetted forward). When the
// target is closer than the origin, the forward axis is simply turned to face it. Returns the
// half-way quaternion unnormalised (|hit| = |to_target|, so it needs no square root).
glm::quat aimRotation(const glm::vec3& origin, const glm::vec3& forward, const glm::vec3& to_target) {
  const float along = glm::dot(forward, origin);
  const float across2 = glm::dot(origin, origin) - along * along;
  const float r2 = glm::dot(to_target, to_target);
  if (across2 > r2) return rotationBetween(forward, to_target - origin);
  const glm::vec3 hit = origin + forward * (std::sqrt(r2 - across2) - along);
  const float d = glm::dot(hit, to_target);
  if (!(r2 > 1e-24f) || d < -0.999999f * r2) return rotationBetween(hit, to_target);
  const glm::vec3 c = glm::cross(hit, to_target);
  return glm::quat(r2 + d, c.x, c.y, c.z);
}

}  // namespace

bool GazeJob::validate() const {
  const std::size_t n = parents.size();
  if (model.size() != n || local.size() != n) return false;
  if (chain.empty() || chain.size() > static_cast<std::size_t>(kMaxGazeJoints) || eyes.size() > 2) {
    return false;
  }
  for (const GazeJoint& g : chain) {
    if (g.joint < 0 || static_cast<std::size_t>(g.joint) >= n) return false;
  }
  for (const GazeJoint& g : eyes) {
    if (g.joint < 0 || static_cast<std::size_t>(g.joint) >= n) return false;
  }
  for (std::size_t i = 1; i < chain.size(); ++i) {
    if (chain[i].joint <= chain[i - 1].joint) return false;  // descendants come later
  }
  return finite3(target) && finite3(origin_local) && finite3(forward_local) &&
         glm::dot(forward_local, forward_local) > 1e-12f && weight01 >= 0.0f && weight01 <= 1.0f;
}

bool GazeJob::run() const {
  if (!validate()) return false;
  const glm::quat identity(1, 0, 0, 0);
  const std::size_t n = chain.size();
  // Pre-solve model rotations of the chain joints, and of their parents where the parent is not
  // the previous chain joint: independent of the solve, so they overlap with it.
  glm::quat joint_rot[kMaxGazeJoints], parent_rot[kMaxGazeJoints];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = static_cast<std::size_t>(chain[i].joint);
    const int p = parents[j];
    joint_rot[i] = rotationOf(model[j]);
    parent_rot[i] = p < 0 || (i > 0 && p == chain[i - 1].joint)
                        ? identity
                        : rotationOf(model[static_cast<std::size_t>(p)]);
  }
  const glm::mat4& top = model[static_cast<std::size_t>(chain.back().joint)];
  glm::vec3 origin = glm::vec3(top * glm::vec4(origin_local, 1.0f));
  glm::vec3 forward = glm::mat3(top) * forward_local;
  forward *= 1.0f / std::sqrt(glm::dot(forward, forward));
  // Accumulated correction as a rigid map x -> acc_rot * x + acc_t (model space).
  glm::quat acc_rot = identity;
  glm::vec3 acc_t(0.0f);

  // New model rotations N = dq * acc * J of the joints solved so far; a joint's new local rotation
  // is conj(N_parent) * N. Parents outside the chain are only moved by acc.
  glm::quat prev_new = identity;
  for (std::size_t i = 0; i < n; ++i) {
    const GazeJoint& g = chain[i];
    const std::size_t j = static_cast<std::size_t>(g.joint);
    const int p = parents[j];
    const glm::quat parent_new = p < 0 ? identity
                                 : (i > 0 && p == chain[i - 1].joint) ? prev_new
                                                                      : acc_rot * parent_rot[i];
    const glm::vec3 pivot = rotate(acc_rot, glm::vec3(model[j][3])) + acc_t;
    const float w = g.weight01 * weight01;
    glm::quat dq = identity;
    if (w > 0.0f) {
      dq = shareAndLimit(aimRotation(origin - pivot, forward, target - pivot), glm::min(w, 1.0f),
                         g.max_angle_rad);
    }
    const glm::quat joint_new = dq * (acc_rot * joint_rot[i]);
    local[j].rotation = unit(glm::conjugate(parent_new) * joint_new);
    prev_new = joint_new;
    origin = pivot + rotate(dq, origin - pivot);
    forward = rotate(dq, forward);
    acc_t = pivot + rotate(dq, acc_t - pivot);
    acc_rot = dq * acc_rot;
  }

  const int last = chain.back().joint;
  for (const GazeJoint& g : eyes) {
    const std::size_t j = static_cast<std::size_t>(g.joint);
    const int p = parents[j];
    const glm::quat eye_parent = p == last ? prev_new
                                 : acc_rot * (p < 0 ? identity : rotationOf(model[static_cast<std::size_t>(p)]));
    const glm::quat eye_rot = acc_rot * rotationOf(model[j]);
    const glm::vec3 eye_pos = rotate(acc_rot, glm::vec3(model[j][3])) + acc_t;
    const glm::vec3 eye_fwd = rotate(eye_rot, eye_forward_local);
    const glm::quat dq = shareAndLimit(rotationBetween(eye_fwd, target - eye_pos),
                                       glm::clamp(g.weight01 * weight01, 0.0f, 1.0f), g.max_angle_rad);
    local[j].rotation = unit(glm::conjugate(eye_parent) * dq * eye_rot);
  }
  return true;
}

}  // namespace anima::body
