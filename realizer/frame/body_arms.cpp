// The arms: gesture phases after McNeill (1992) filled as AsapRealizer does (preparation from the
// current pose, pre-stroke hold, stroke through the lexicon's key poses, post-stroke hold,
// retraction to rest), coarticulation by Greta's threshold, pointing by aiming the index finger.
#include "realizer/frame/body_frame.h"

#include <algorithm>
#include <cmath>

#include "body/transform.h"
#include "realizer/frame/detail/body_math.h"

namespace anima::realizer {

using namespace body_detail;

void BodyFrame::applyArm(int side, const ArmPose& right_space, character::NormalizedPose& pose) const {
  const ArmPose a = side == 0 ? right_space : mirroredPose(right_space);
  auto set = [&](B b, const glm::quat& q) { pose.rotation[static_cast<size_t>(idx(b))] = q; };
  const bool right = side == 0;
  set(right ? B::rightShoulder : B::leftShoulder, a.shoulder);
  set(right ? B::rightUpperArm : B::leftUpperArm, a.upper);
  set(right ? B::rightLowerArm : B::leftLowerArm, a.lower);
  set(right ? B::rightHand : B::leftHand, a.hand);
  // Fingers curl about the palm's axis (T-pose: palm down, fingers along -X for the right hand).
  static constexpr B kFingers[2][4][3] = {
      {{B::rightIndexProximal, B::rightIndexIntermediate, B::rightIndexDistal},
       {B::rightMiddleProximal, B::rightMiddleIntermediate, B::rightMiddleDistal},
       {B::rightRingProximal, B::rightRingIntermediate, B::rightRingDistal},
       {B::rightLittleProximal, B::rightLittleIntermediate, B::rightLittleDistal}},
      {{B::leftIndexProximal, B::leftIndexIntermediate, B::leftIndexDistal},
       {B::leftMiddleProximal, B::leftMiddleIntermediate, B::leftMiddleDistal},
       {B::leftRingProximal, B::leftRingIntermediate, B::leftRingDistal},
       {B::leftLittleProximal, B::leftLittleIntermediate, B::leftLittleDistal}}};
  static constexpr float kJoint[3] = {1.0f, 1.1f, 0.8f};
  const float sign = right ? 1.0f : -1.0f;
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < 3; ++k)
      set(kFingers[side][f][k], glm::angleAxis(sign * a.curl_deg[static_cast<size_t>(f + 1)] * kJoint[k] * kDeg, glm::vec3(0, 0, 1)));
  const glm::vec3 thumb_axis = glm::normalize(glm::vec3(0.8f, 0.0f, 0.6f * sign));
  const B thumbs[3] = {right ? B::rightThumbMetacarpal : B::leftThumbMetacarpal, right ? B::rightThumbProximal : B::leftThumbProximal,
                       right ? B::rightThumbDistal : B::leftThumbDistal};
  static constexpr float kThumb[3] = {0.4f, 0.8f, 0.8f};
  for (int k = 0; k < 3; ++k) set(thumbs[k], glm::angleAxis(a.curl_deg[0] * kThumb[k] * kDeg, sign > 0 ? thumb_axis : glm::vec3(-thumb_axis.x, 0, thumb_axis.z)));
}

ArmPose BodyFrame::pointingPose(const Program& p, int side, const HumanoidFk& base) const {
  // Works in the arm's own side; returned in right-arm space.
  const bool right = side == 0;
  const B shoulder_b = right ? B::rightShoulder : B::leftShoulder;
  const B upper_b = right ? B::rightUpperArm : B::leftUpperArm;
  const auto parent = static_cast<size_t>(idx(rig_.has(shoulder_b) ? shoulder_b : B::upperChest));
  const glm::quat parent_world = base.world[parent];
  const glm::vec3 shoulder = base.position[static_cast<size_t>(idx(upper_b))];
  const glm::vec3 target = targetOf(p);
  glm::vec3 d = target - shoulder;
  if (glm::length(d) < 1e-4f) d = glm::vec3(0, 0, 1);
  d = glm::normalize(d);
  // Upper arm along the line, the elbow nearly straight, the index finger out.
  ArmPose pose;
  const float t_sign = right ? 1.0f : -1.0f;
  const glm::vec3 tdir(-t_sign, 0, 0);
  const glm::vec3 local_d = glm::conjugate(parent_world) * d;
  pose.shoulder = glm::quat(1, 0, 0, 0);
  pose.upper = body::rotationBetween(tdir, local_d);
  pose.lower = glm::angleAxis(t_sign * 6.0f * kDeg, glm::vec3(0, 1, 0));
  pose.hand = glm::angleAxis(-70.0f * kDeg, glm::vec3(1, 0, 0));
  pose.curl_deg = {40, 0, 85, 90, 95};
  // Two corrections: aim the hand->fingertip line at the target.
  for (int iter = 0; iter < 2; ++iter) {
    const glm::quat gu = parent_world * pose.upper;
    const glm::quat gl = gu * pose.lower;
    const glm::quat gh = gl * pose.hand;
    const B lower_b = right ? B::rightLowerArm : B::leftLowerArm;
    const B hand_b = right ? B::rightHand : B::leftHand;
    const B tip_b = right ? B::rightIndexDistal : B::leftIndexDistal;
    const glm::vec3 elbow = shoulder + gu * (tpose_[static_cast<size_t>(idx(lower_b))] - tpose_[static_cast<size_t>(idx(upper_b))]);
    const glm::vec3 wrist = elbow + gl * (tpose_[static_cast<size_t>(idx(hand_b))] - tpose_[static_cast<size_t>(idx(lower_b))]);
    glm::vec3 tip_off = rig_.has(tip_b) ? tpose_[static_cast<size_t>(idx(tip_b))] - tpose_[static_cast<size_t>(idx(hand_b))]
                                        : glm::vec3(-t_sign * 0.15f, 0, 0);
    const glm::vec3 tip = wrist + gh * tip_off;
    const glm::vec3 have = tip - shoulder;
    const glm::vec3 want = target - shoulder;
    if (glm::length(have) < 1e-4f || glm::length(want) < 1e-4f) break;
    const glm::quat fix_world = body::rotationBetween(have, want);
    pose.upper = glm::normalize(glm::conjugate(parent_world) * fix_world * parent_world * pose.upper);
  }
  return right ? pose : mirroredPose(pose);
}

ArmPose BodyFrame::programArm(const Program& p, int side, double t, const ArmPose& from, const ArmPose& rest,
                              const HumanoidFk& base) const {
  if (t >= p.cut_s) {
    const ArmPose at_cut = programArm(p, side, p.cut_s - 1e-9, from, rest, base);
    return blendPose(at_cut, rest, ease((t - p.cut_s) / kRetract_s));
  }
  const PhaseTimes& s = p.t;
  if (p.kind == ProgramKind::Pointing) {
    const ArmPose aim = pointingPose(p, side, base);
    if (t < s.ready_s) return blendPose(from, aim, ease(phase01(t, s.start_s, s.ready_s)));
    if (t < s.relax_s || p.hold_to_next[side]) return aim;
    return blendPose(aim, rest, ease(phase01(t, s.relax_s, s.end_s)));
  }
  const HandForm& h = (side == 1 && p.gesture->left) ? *p.gesture->left : p.gesture->right;
  if (t < s.ready_s) return blendPose(from, h.ready, ease(phase01(t, s.start_s, s.ready_s)));
  if (t < s.stroke_start_s) return h.ready;
  const int n = static_cast<int>(h.stroke.size());
  const ArmPose& last = h.stroke.back();
  if (t < s.stroke_end_s) {
    // Keys: ready at strokeStart, stroke[0..peak] up to the stroke point, the rest to strokeEnd.
    double prev_t = s.stroke_start_s;
    const ArmPose* prev = &h.ready;
    for (int i = 0; i < n; ++i) {
      double ki;
      if (i <= h.peak) ki = s.stroke_start_s + (s.stroke_s - s.stroke_start_s) * (i + 1) / (h.peak + 1);
      else ki = s.stroke_s + (s.stroke_end_s - s.stroke_s) * (i - h.peak) / (n - 1 - h.peak);
      if (t < ki) return blendPose(*prev, h.stroke[static_cast<size_t>(i)], ease(phase01(t, prev_t, ki)));
      prev_t = ki;
      prev = &h.stroke[static_cast<size_t>(i)];
    }
    return last;
  }
  if (t < s.relax_s || p.hold_to_next[side]) return last;
  return blendPose(last, rest, ease(phase01(t, s.relax_s, s.end_s)));
}

ArmPose BodyFrame::armTarget(int side, double t, const ArmPose& rest, const HumanoidFk& base) {
  const int want = side == 0 ? 1 : -1;
  int owner = -1;
  for (size_t i = 0; i < programs_.size(); ++i) {
    const Program& p = programs_[i];
    if (p.t.start_s > t) break;
    if (p.kind != ProgramKind::Gesture && p.kind != ProgramKind::Pointing) continue;
    if (p.side != 0 && p.side != want) continue;
    if (p.kind == ProgramKind::Gesture && !p.gesture) continue;
    double until = p.hold_to_next[side] ? p.hold_until_s[side] : p.t.end_s;
    if (p.cut_s < kNever) until = std::min(until, p.cut_s + kRetract_s);
    if (t < until) owner = static_cast<int>(i);  // the latest start wins
  }
  ArmState& a = arm_[side];
  if (owner != a.owner) {
    a.owner = owner;
    a.from = a.output;
  }
  if (owner < 0) {
    // Nobody owns the arm: back to rest from wherever it was, gently.
    a.output = blendPose(a.output, rest, 0.2f);
    return a.output;
  }
  a.output = programArm(programs_[static_cast<size_t>(owner)], side, t, a.from, rest, base);
  return a.output;
}

}  // namespace anima::realizer
