// Gaze after Pejsa et al. (2015) and SmartBody's gaze controller (shares over the chain, the eyes
// first, per-joint limits); saccades after Lee, Badler & Badler (2002), "Eyes Alive" (amplitude,
// direction and interval statistics, duration 25 ms + 2.4 ms/deg).
#include "realizer/frame/body_frame.h"

#include <algorithm>
#include <cmath>

#include "body/transform.h"
#include "realizer/frame/detail/body_math.h"

namespace anima::realizer {

using namespace body_detail;

BodyFrame::GazeAngles BodyFrame::gazeAnglesFor(const Program& p, const HumanoidFk& base) const {
  GazeAngles out;
  const glm::vec3 eyes = rig_.has(B::leftEye) && rig_.has(B::rightEye)
                             ? 0.5f * (base.position[static_cast<size_t>(idx(B::leftEye))] + base.position[static_cast<size_t>(idx(B::rightEye))])
                             : base.position[static_cast<size_t>(idx(B::head))];
  glm::vec3 d = targetOf(p) - eyes;
  if (glm::length(d) < 1e-4f) return out;
  d = yawPitchRoll(p.offset_yaw_rad, -p.offset_pitch_rad, 0.0f) * glm::normalize(d);
  const glm::vec2 want = yawPitchOf(d);
  const glm::vec2 have = yawPitchOf(base.world[static_cast<size_t>(idx(B::head))] * glm::vec3(0, 0, 1));
  glm::vec2 delta(wrapPi(want.x - have.x), want.y - have.y);
  GazeInfluence inf = p.influence;
  const float mag = std::max(std::abs(delta.x), std::abs(delta.y));
  if (inf == GazeInfluence::Auto)
    inf = mag <= kEyeFirst ? GazeInfluence::Eyes : mag <= 50 * kDeg ? GazeInfluence::Neck : mag <= 85 * kDeg ? GazeInfluence::Shoulder
                                                                      : mag <= 130 * kDeg ? GazeInfluence::Waist : GazeInfluence::Whole;
  const float* share = kShares[static_cast<int>(inf)];
  // The eyes keep the first 15 degrees; the body does the rest.
  auto body = [](float v) { return v > kEyeFirst ? v - kEyeFirst : v < -kEyeFirst ? v + kEyeFirst : 0.0f; };
  glm::vec2 rest(body(delta.x), body(delta.y));
  float total_share = 0;
  for (int j = 0; j < 6; ++j) total_share += share[j];
  if (total_share <= 0.0f) return out;
  for (int axis = 0; axis < 2; ++axis) {
    float left = rest[axis];
    const float* limit = axis == 0 ? kYawLimit : kPitchLimit;
    float overflow = 0.0f;
    for (int j = 0; j < 6; ++j) {
      if (share[j] <= 0.0f || !rig_.has(kChain[j])) {
        overflow += left * share[j] / total_share;
        continue;
      }
      const float want_j = left * share[j] / total_share;
      const float got = std::clamp(want_j, -limit[j], limit[j]);
      out.yaw_pitch[static_cast<size_t>(j)][axis] = got;
      overflow += want_j - got;
    }
    // What limits refused goes up the chain (head first), while room remains.
    for (int j = 5; j >= 1 && std::abs(overflow) > 1e-5f; --j) {
      if (share[j] <= 0.0f || !rig_.has(kChain[j])) continue;
      float& v = out.yaw_pitch[static_cast<size_t>(j)][axis];
      const float room = std::clamp(v + overflow, -limit[j], limit[j]) - v;
      v += room;
      overflow -= room;
    }
  }
  return out;
}

void BodyFrame::gaze(double t, character::NormalizedPose& pose, const HumanoidFk& base, float& weight) {
  weight = 0.0f;
  int owner = -1;
  int shift = -1;
  for (size_t i = 0; i < programs_.size(); ++i) {
    const Program& p = programs_[i];
    if (p.t.start_s > t) break;
    if (p.kind == ProgramKind::GazeShift) shift = static_cast<int>(i), owner = static_cast<int>(i);
    if (p.kind != ProgramKind::Gaze) continue;
    const double stop = std::min(p.t.end_s, p.cut_s + kRetract_s);
    if (t < stop) owner = static_cast<int>(i);
  }
  GazeState& g = gaze_;
  if (owner != g.owner) {
    g.owner = owner;
    g.from = g.output;
  }
  GazeAngles rest;
  if (shift >= 0) rest = gazeAnglesFor(programs_[static_cast<size_t>(shift)], base);
  auto lerp = [](const GazeAngles& a, const GazeAngles& b, float u) {
    GazeAngles o;
    for (size_t j = 0; j < 6; ++j) o.yaw_pitch[j] = a.yaw_pitch[j] + (b.yaw_pitch[j] - a.yaw_pitch[j]) * u;
    return o;
  };
  if (owner < 0) {
    g.output = lerp(g.output, rest, 0.15f);
  } else {
    const Program& p = programs_[static_cast<size_t>(owner)];
    const GazeAngles aim = gazeAnglesFor(p, base);
    const double head_from = p.t.start_s + kHeadLatency_s;
    if (p.kind == ProgramKind::GazeShift) {
      g.output = lerp(g.from, aim, ease(phase01(t, head_from, std::max(p.t.end_s, head_from + 0.2))));
      weight = 1.0f;
    } else if (t >= p.cut_s) {
      g.output = lerp(aim, rest, ease((t - p.cut_s) / kRetract_s));
      weight = 1.0f - ease((t - p.cut_s) / kRetract_s);
    } else if (t < p.t.ready_s) {
      const float u = ease(phase01(t, head_from, p.t.ready_s));
      g.output = lerp(g.from, aim, u);
      weight = ease(phase01(t, p.t.start_s, p.t.ready_s));
    } else if (t < p.t.relax_s) {
      g.output = aim;
      weight = 1.0f;
    } else {
      const float u = ease(phase01(t, p.t.relax_s, p.t.end_s));
      g.output = lerp(aim, rest, u);
      weight = 1.0f - u;
    }
  }
  for (int j = 0; j < 6; ++j) {
    const glm::vec2 yp = g.output.yaw_pitch[static_cast<size_t>(j)];
    if (yp.x == 0.0f && yp.y == 0.0f) continue;
    auto& q = pose.rotation[static_cast<size_t>(idx(kChain[j]))];
    q = yawPitchRoll(yp.x, yp.y, 0.0f) * q;
  }
}

void BodyFrame::eyes(double t, character::NormalizedPose& pose) {
  if (!rig_.has(B::head)) return;
  // Which aim is active: a gaze between its start and relax (or a gazeShift from its start),
  // else the rest gaze, else idle saccades.
  int aim = -1;
  for (size_t i = 0; i < programs_.size(); ++i) {
    const Program& p = programs_[i];
    if (p.t.start_s > t) break;
    if (p.kind == ProgramKind::GazeShift) aim = static_cast<int>(i);
    if (p.kind == ProgramKind::Gaze && t < std::min(p.t.relax_s, p.cut_s)) aim = static_cast<int>(i);
  }
  const glm::quat head = fk_.world[static_cast<size_t>(idx(B::head))];
  const glm::vec3 eye_mid = headPosition();
  EyeState& e = eye_;
  // Idle saccades (Lee et al. 2002): mutual gaze and brief looks away, Gaussian intervals.
  if (aim < 0 && options_.idle && t >= e.next_saccade_s) {
    const auto k = static_cast<uint64_t>(t * 1000.0);
    const bool away = e.idle_offset == glm::vec2(0.0f) && uniform01(options_.seed, k * 7 + 1) < 0.6;
    if (away) {
      const double u = std::max(uniform01(options_.seed, k * 7 + 2) * 15.0, 1e-3);
      const float amp = static_cast<float>(std::min(-6.9 * std::log(u / 15.7), 10.0)) * kDeg;
      const float dir = static_cast<float>(std::floor(uniform01(options_.seed, k * 7 + 3) * 8.0)) * kPi / 4.0f;
      const float vertical = std::abs(std::sin(dir)) > 0.9f ? 0.5f : std::abs(std::sin(dir)) > 0.5f ? 0.75f : 1.0f;
      e.idle_offset = glm::vec2(std::cos(dir), std::sin(dir) * 0.6f) * amp * vertical;
      e.next_saccade_s = t + std::clamp(0.93 + 0.8 * (uniform01(options_.seed, k * 7 + 4) - 0.5), 0.3, 2.0);
    } else {
      e.idle_offset = glm::vec2(0.0f);
      e.next_saccade_s = t + std::clamp(3.1 + 3.0 * (uniform01(options_.seed, k * 7 + 5) - 0.5), 0.8, 6.0);
    }
    e.aim_key = -3;  // force a new saccade below
  }
  glm::vec3 to_dir;  // head frame
  glm::vec3 target(0.0f);
  bool has_target = false;
  if (aim >= 0) {
    const Program& p = programs_[static_cast<size_t>(aim)];
    glm::vec3 d = targetOf(p) - eye_mid;
    if (glm::length(d) > 1e-4f) {
      d = yawPitchRoll(p.offset_yaw_rad, -p.offset_pitch_rad, 0.0f) * glm::normalize(d);
      target = eye_mid + d * glm::length(targetOf(p) - eye_mid);
      has_target = true;
      to_dir = glm::normalize(glm::conjugate(head) * d);
    } else {
      to_dir = glm::vec3(0, 0, 1);
    }
  } else {
    to_dir = yawPitchRoll(e.idle_offset.x, -e.idle_offset.y, 0.0f) * glm::vec3(0, 0, 1);
  }
  const int key = aim >= 0 ? aim : -1;
  if (key != e.aim_key) {
    e.aim_key = key;
    e.from_dir = e.output_dir;
    e.since_s = t;
    const float amp = std::acos(std::clamp(glm::dot(e.from_dir, to_dir), -1.0f, 1.0f)) / kDeg;
    e.duration_s = 0.025 + 0.0024 * amp;  // main sequence
  }
  const float u = ease(phase01(t, e.since_s, e.since_s + e.duration_s));
  const glm::vec3 dir_mid = glm::normalize(glm::mix(e.from_dir, to_dir, u));
  e.output_dir = dir_mid;
  const glm::vec2 mid_yp = yawPitchOf(dir_mid);
  eye_pitch_rad_ = mid_yp.y;
  // Each eye on its own line to the target (convergence), else parallel.
  for (B eye : {B::leftEye, B::rightEye}) {
    if (!rig_.has(eye)) continue;
    glm::vec3 d = dir_mid;
    if (has_target && u >= 1.0f) {
      const glm::vec3 v = target - fk_.position[static_cast<size_t>(idx(eye))];
      if (glm::length(v) > 1e-4f) d = glm::normalize(glm::conjugate(head) * v);
    }
    glm::vec2 yp = yawPitchOf(d);
    yp.x = std::clamp(yp.x, -kEyeYaw, kEyeYaw);
    yp.y = std::clamp(yp.y, -kEyePitch, kEyePitch);
    pose.rotation[static_cast<size_t>(idx(eye))] = yawPitchRoll(yp.x, yp.y, 0.0f);
  }
}

}  // namespace anima::realizer
