// Posture (stance, pose parts, leaning), the walk cycle with root motion, and the idle layer
// (breathing at SmartBody's 15 breaths a minute, weight shift, head drift).
#include "realizer/frame/body_frame.h"

#include <algorithm>
#include <cmath>

#include "body/transform.h"
#include "realizer/frame/detail/body_math.h"

namespace anima::realizer {

using namespace body_detail;

void BodyFrame::restPosture(double t, character::NormalizedPose& pose, ArmPose (&arm_rest)[2]) {
  // The posture as parameters, blended program by program in start order: stance weights, lean,
  // open legs and the arms' rest. A posture returns at its end; a postureShift stays.
  struct State {
    float stance[5] = {1, 0, 0, 0, 0};  // Standing, Sitting, Crouching, Kneeling, Lying
    float lean = 0, open = 0;
  } cur;
  arm_rest[0] = arm_rest[1] = lexicon_.rest();
  for (const Program& p : programs_) {
    if (p.t.start_s > t) break;
    if (p.kind != ProgramKind::Posture && p.kind != ProgramKind::PostureShift) continue;
    float w;
    if (p.kind == ProgramKind::PostureShift) w = ease(phase01(t, p.t.start_s, p.t.end_s));
    else if (t < p.t.ready_s) w = ease(phase01(t, p.t.start_s, p.t.ready_s));
    else if (t < p.t.relax_s && t < p.cut_s) w = 1.0f;
    else w = 1.0f - ease(phase01(t, std::min(p.t.relax_s, p.cut_s), std::min(p.t.end_s, p.cut_s + 1.0)));
    if (w <= 0.0f) continue;
    for (int k = 0; k < 5; ++k) cur.stance[k] += ((k == static_cast<int>(p.stance) ? 1.0f : 0.0f) - cur.stance[k]) * w;
    cur.lean += (p.lean_rad - cur.lean) * w;
    cur.open += ((p.legs_open ? 1.0f : 0.0f) - cur.open) * w;
    for (int side = 0; side < 2; ++side) {
      const PostureArms* arms = p.posture_arms[side];
      const ArmPose& target = !arms ? lexicon_.rest() : (side == 1 && arms->left) ? *arms->left : arms->right;
      arm_rest[side] = blendPose(arm_rest[side], target, w);
    }
  }
  // Per stance: thigh pitch (- forward), knee, foot, hips drop (in leg lengths), spine pitch (+ forward).
  struct Legs {
    float thigh_deg, knee_deg, foot_deg, drop, back_m, spine_deg;
  };
  static constexpr Legs kStances[5] = {
      {0, 0, 0, 0, 0, 0}, {-88, 88, 0, 0.5f, 0.05f, 0}, {-105, 130, -20, 0.45f, 0.1f, 22}, {0, 90, 55, 0.5f, 0, 0},
      {0, 0, 0, 0, 0, 0}};
  const float leg = glm::length(tpose_[static_cast<size_t>(idx(B::leftUpperLeg))] - tpose_[static_cast<size_t>(idx(B::leftFoot))]);
  float thigh = 0, knee = 0, foot = 0, drop = 0, back = 0, spine = cur.lean;
  for (int k = 0; k < 5; ++k) {
    const Legs& l = kStances[k];
    thigh += cur.stance[k] * l.thigh_deg * kDeg;
    knee += cur.stance[k] * l.knee_deg * kDeg;
    foot += cur.stance[k] * l.foot_deg * kDeg;
    drop += cur.stance[k] * l.drop * leg;
    back += cur.stance[k] * l.back_m * rig_.height_m / 1.7f;
    spine += cur.stance[k] * l.spine_deg * kDeg;
  }
  auto& r = pose.rotation;
  const float open = 6.0f * kDeg * cur.open;
  r[static_cast<size_t>(idx(B::leftUpperLeg))] = glm::angleAxis(open, glm::vec3(0, 0, 1)) * glm::angleAxis(thigh, glm::vec3(1, 0, 0));
  r[static_cast<size_t>(idx(B::rightUpperLeg))] = glm::angleAxis(-open, glm::vec3(0, 0, 1)) * glm::angleAxis(thigh, glm::vec3(1, 0, 0));
  r[static_cast<size_t>(idx(B::leftLowerLeg))] = glm::angleAxis(knee, glm::vec3(1, 0, 0));
  r[static_cast<size_t>(idx(B::rightLowerLeg))] = glm::angleAxis(knee, glm::vec3(1, 0, 0));
  r[static_cast<size_t>(idx(B::leftFoot))] = glm::angleAxis(foot, glm::vec3(1, 0, 0));
  r[static_cast<size_t>(idx(B::rightFoot))] = glm::angleAxis(foot, glm::vec3(1, 0, 0));
  r[static_cast<size_t>(idx(B::spine))] = glm::angleAxis(0.5f * spine, glm::vec3(1, 0, 0));
  r[static_cast<size_t>(idx(B::chest))] = glm::angleAxis(0.5f * spine, glm::vec3(1, 0, 0));
  pose.hips_offset_m += glm::vec3(0.0f, -drop, -back);
  if (const float lie = cur.stance[4]; lie > 0.0f) {
    // On the back: the body turns about the hips, which come down near the floor.
    const float hips_y = tpose_[static_cast<size_t>(idx(B::hips))].y;
    r[static_cast<size_t>(idx(B::hips))] = glm::angleAxis(-90.0f * kDeg * lie, glm::vec3(1, 0, 0));
    pose.hips_offset_m += glm::vec3(0.0f, -(hips_y - 0.12f * rig_.height_m / 1.7f) * lie, 0.0f);
  }
}

void BodyFrame::locomotion(double t, character::NormalizedPose& pose, float& gait) {
  gait = 0.0f;
  glm::vec3 at = root_position_;
  float heading = root_heading_;
  double walked = 0.0;
  for (const Program& p : programs_) {
    if (p.t.start_s > t) break;
    if (p.kind != ProgramKind::Locomotion) continue;
    const double stop = std::min(p.t.end_s, p.cut_s);
    const double dur = std::max(p.t.end_s - p.t.start_s, 1e-3);
    const glm::vec3 path = p.target - p.walk_from;
    const double length = glm::length(path);
    // Trapezoidal speed: 0.5 s to speed up and to slow down (C1 in position).
    const double ramp = std::min(0.5, dur / 3.0);
    const double vmax = length / (dur - ramp);
    auto distance = [&](double tt) {
      const double u = std::clamp(tt - p.t.start_s, 0.0, dur);
      if (u < ramp) return 0.5 * vmax * u * u / ramp;
      if (u < dur - ramp) return vmax * (ramp * 0.5 + (u - ramp));
      const double r = dur - u;
      return length - 0.5 * vmax * r * r / ramp;
    };
    const double tt = std::min(t, stop);
    const double d = distance(tt);
    at = length > 1e-6 ? p.walk_from + path * static_cast<float>(d / length) : p.walk_from;
    const float turn = ease(phase01(tt, p.t.start_s, p.t.start_s + std::min(0.6, dur * 0.4)));
    heading = p.walk_heading_from_rad + (p.walk_heading_rad - p.walk_heading_from_rad) * turn;
    if (t < stop) {
      const double u = t - p.t.start_s;
      const double speed = u < ramp ? vmax * u / ramp : u > dur - ramp ? vmax * (dur - u) / ramp : vmax;
      gait = static_cast<float>(std::clamp(speed / 1.2, 0.0, 1.0));
      walked = d;
    }
  }
  pose.hips_offset_m += at;
  pose.rotation[static_cast<size_t>(idx(B::hips))] = glm::angleAxis(heading, glm::vec3(0, 1, 0)) * pose.rotation[static_cast<size_t>(idx(B::hips))];
  if (gait <= 0.0f) return;
  // Walk cycle: one stride = two steps; the legs swing in antiphase, the knee bends in swing.
  const float scale = rig_.height_m / 1.7f;
  const double stride = 1.3 * scale;
  const float phi = static_cast<float>(2.0 * kPi * walked / stride);
  auto& r = pose.rotation;
  const float swing = 24.0f * kDeg * gait;
  for (int side = 0; side < 2; ++side) {
    const float ph = phi + (side == 0 ? 0.0f : kPi);
    const B up = side == 0 ? B::leftUpperLeg : B::rightUpperLeg;
    const B low = side == 0 ? B::leftLowerLeg : B::rightLowerLeg;
    const B foot = side == 0 ? B::leftFoot : B::rightFoot;
    const float thigh = -swing * std::sin(ph);                      // + forward
    const float knee = gait * (8.0f + 50.0f * std::max(0.0f, std::sin(ph + 0.9f * kPi / 2.0f))) * kDeg;
    r[static_cast<size_t>(idx(up))] = glm::angleAxis(thigh, glm::vec3(1, 0, 0)) * r[static_cast<size_t>(idx(up))];
    r[static_cast<size_t>(idx(low))] = glm::angleAxis(knee, glm::vec3(1, 0, 0)) * r[static_cast<size_t>(idx(low))];
    r[static_cast<size_t>(idx(foot))] = glm::angleAxis(-0.4f * knee, glm::vec3(1, 0, 0)) * r[static_cast<size_t>(idx(foot))];
    // Arms swing against the legs.
    const B arm = side == 0 ? B::rightUpperArm : B::leftUpperArm;
    r[static_cast<size_t>(idx(arm))] = glm::angleAxis(0.5f * thigh, glm::vec3(1, 0, 0)) * r[static_cast<size_t>(idx(arm))];
  }
  pose.hips_offset_m.y += -0.02f * scale * gait * (0.5f - 0.5f * std::cos(2.0f * phi));
  pose.rotation[static_cast<size_t>(idx(B::hips))] =
      pose.rotation[static_cast<size_t>(idx(B::hips))] * glm::angleAxis(4.0f * kDeg * gait * std::sin(phi), glm::vec3(0, 1, 0));
}

void BodyFrame::idle(double t, character::NormalizedPose& pose, float head_free, float gait) {
  if (!options_.idle) return;
  auto& r = pose.rotation;
  auto pre = [&](B b, const glm::quat& q) { r[static_cast<size_t>(idx(b))] = q * r[static_cast<size_t>(idx(b))]; };
  // Breathing: 15 breaths a minute (SmartBody's default), chest and shoulders.
  const float breath = static_cast<float>(std::sin(2.0 * kPi * t / 4.0 + idle_phase_[0]));
  pre(B::chest, glm::angleAxis(-0.7f * kDeg * breath, glm::vec3(1, 0, 0)));
  pre(B::upperChest, glm::angleAxis(-0.6f * kDeg * breath, glm::vec3(1, 0, 0)));
  pre(B::neck, glm::angleAxis(0.8f * kDeg * breath, glm::vec3(1, 0, 0)));
  pre(B::rightShoulder, glm::angleAxis(-0.8f * kDeg * breath, glm::vec3(0, 0, 1)));
  pre(B::leftShoulder, glm::angleAxis(0.8f * kDeg * breath, glm::vec3(0, 0, 1)));
  // Weight shift: a slow sway of the hips, the spine counters it.
  const float still = 1.0f - gait;
  const float sway = still * static_cast<float>(std::sin(2.0 * kPi * t / 9.0 + idle_phase_[1]));
  pose.hips_offset_m.x += 0.012f * rig_.height_m / 1.7f * sway;
  pre(B::hips, glm::angleAxis(1.0f * kDeg * sway, glm::vec3(0, 0, 1)));
  pre(B::spine, glm::angleAxis(-1.4f * kDeg * sway, glm::vec3(0, 0, 1)));
  pre(B::leftUpperLeg, glm::angleAxis(-1.0f * kDeg * sway, glm::vec3(0, 0, 1)));
  pre(B::rightUpperLeg, glm::angleAxis(-1.0f * kDeg * sway, glm::vec3(0, 0, 1)));
  // Head drift where no behaviour owns the head.
  if (head_free > 0.0f) {
    const double a = 0.31 * t + idle_phase_[2], b = 0.73 * t + idle_phase_[3], c = 0.23 * t + idle_phase_[4];
    const float yaw = head_free * 1.6f * kDeg * static_cast<float>(0.7 * std::sin(a) + 0.3 * std::sin(b));
    const float pitch = head_free * 1.0f * kDeg * static_cast<float>(0.6 * std::sin(c) + 0.4 * std::sin(1.7 * b));
    pre(B::head, yawPitchRoll(yaw, pitch, 0.0f));
  }
}

}  // namespace anima::realizer
