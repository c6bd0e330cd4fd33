// Distributed look-at: each chain joint takes a weighted share of the aim rotation still missing
// (the scheme of ozz-animation's look-at sample, IKAimJob per joint, and of SmartBody's gaze
// controller), then the eyes aim exactly. The aim origin moves when a joint turns about its own
// pivot, so each joint re-aims a few times (fixed point; converges when the target is farther
// than the origin offset).
#include "body/gaze.h"

#include <cmath>

#include "body/transform.h"

namespace anima::body {

namespace {

bool finite3(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

glm::quat rotationOf(const glm::mat4& m) {
  glm::mat3 r(m);
  r[0] = glm::normalize(r[0]);
  r[1] = glm::normalize(r[1]);
  r[2] = glm::normalize(r[2]);
  return glm::normalize(glm::quat_cast(r));
}

glm::quat limitAngle(const glm::quat& q_in, float max_rad) {
  const glm::quat q = alignHemisphere(q_in, glm::quat(1, 0, 0, 0));
  const float a = rotationAngle(q);
  if (a <= max_rad || a < 1e-7f) return q;
  return glm::angleAxis(glm::max(max_rad, 0.0f), glm::normalize(glm::vec3(q.x, q.y, q.z)));
}

glm::quat fraction(const glm::quat& q, float w) {
  const glm::quat identity(1, 0, 0, 0);
  if (w >= 1.0f) return q;
  return safeNormalize(glm::slerp(identity, alignHemisphere(q, identity), glm::max(w, 0.0f)));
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
  const glm::mat4& top = model[static_cast<std::size_t>(chain.back().joint)];
  glm::vec3 origin = glm::vec3(top * glm::vec4(origin_local, 1.0f));
  glm::vec3 forward = glm::normalize(rotationOf(top) * forward_local);
  // Accumulated correction as a rigid map x -> acc_rot * x + acc_t (model space).
  glm::quat acc_rot = identity;
  glm::vec3 acc_t(0.0f);

  int prev_joint = -1;
  glm::quat prev_rot = identity;
  for (const GazeJoint& g : chain) {
    const std::size_t j = static_cast<std::size_t>(g.joint);
    const int p = parents[j];
    // The parent is usually the previous chain joint: reuse its rotation.
    const glm::quat parent_rot = p < 0 ? identity
                                 : p == prev_joint ? prev_rot
                                                   : rotationOf(model[static_cast<std::size_t>(p)]);
    const glm::quat joint_rot = rotationOf(model[j]);
    prev_joint = g.joint;
    prev_rot = joint_rot;
    const glm::vec3 pivot = acc_rot * glm::vec3(model[j][3]) + acc_t;
    glm::quat dq = identity;
    const float w = g.weight01 * weight01;
    for (int pass = 0; pass < 3 && w > 0.0f; ++pass) {
      const glm::vec3 o = pivot + dq * (origin - pivot);
      const glm::quat full = rotationBetween(dq * forward, target - o) * dq;
      dq = limitAngle(fraction(full, w), g.max_angle_rad);
      if (w < 1.0f) break;  // a share of the missing turn; only a full turn needs the fixed point
    }
    // L' = conj(parent) conj(acc) dq acc joint, with parent and joint the pre-solve rotations.
    local[j].rotation = safeNormalize(glm::conjugate(acc_rot * parent_rot) * dq * acc_rot * joint_rot);
    origin = pivot + dq * (origin - pivot);
    forward = dq * forward;
    acc_t = pivot + dq * (acc_t - pivot);
    acc_rot = dq * acc_rot;
  }

  for (const GazeJoint& g : eyes) {
    const std::size_t j = static_cast<std::size_t>(g.joint);
    const int p = parents[j];
    const glm::quat parent_rot = acc_rot * (p < 0 ? identity : rotationOf(model[static_cast<std::size_t>(p)]));
    const glm::quat eye_rot = acc_rot * rotationOf(model[j]);
    const glm::vec3 eye_pos = acc_rot * glm::vec3(model[j][3]) + acc_t;
    const glm::vec3 eye_fwd = eye_rot * eye_forward_local;
    glm::quat dq = rotationBetween(eye_fwd, target - eye_pos);
    dq = limitAngle(fraction(dq, g.weight01 * weight01), g.max_angle_rad);
    local[j].rotation = safeNormalize(glm::conjugate(parent_rot) * dq * eye_rot);
  }
  return true;
}

}  // namespace anima::body
