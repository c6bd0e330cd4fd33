#include "realizer/frame/body_frame.h"

// Gaze after Pejsa et al. (2015) and SmartBody's gaze controller (shares over the chain, the eyes
// first, per-joint limits); saccades after Lee, Badler & Badler (2002), "Eyes Alive" (amplitude,
// direction and interval statistics, duration 25 ms + 2.4 ms/deg); gesture phases after McNeill
// (1992) with AsapRealizer's phase filling (preparation from the current pose, holds, retraction
// to rest); head nods and shakes as key sequences with anticipation and follow-through (Lasseter
// 1987). Numbers are in shared/reference/realization.md.

#include <algorithm>
#include <cmath>

#include "body/transform.h"

namespace anima::realizer {
namespace {

using character::HumanBone;
using B = HumanBone;
constexpr float kPi = 3.14159265358979f;
constexpr float kDeg = kPi / 180.0f;
constexpr double kRetract_s = 0.45;     // retraction after an interruption
constexpr double kCoarticulate_s = 0.5; // Greta's time-distance threshold
constexpr double kHeadLatency_s = 0.05;

int idx(B b) { return static_cast<int>(b); }

float ease(double u) {
  if (!(u > 0.0)) return 0.0f;
  if (u >= 1.0) return 1.0f;
  const auto f = static_cast<float>(u);
  return f * f * (3.0f - 2.0f * f);
}

double phase01(double t, double a, double b) { return b - a > 1e-6 ? (t - a) / (b - a) : (t >= b ? 1.0 : 0.0); }

glm::quat yawPitchRoll(float yaw, float pitch, float roll) {
  return glm::angleAxis(yaw, glm::vec3(0, 1, 0)) * glm::angleAxis(pitch, glm::vec3(1, 0, 0)) *
         glm::angleAxis(roll, glm::vec3(0, 0, 1));
}

glm::vec2 yawPitchOf(const glm::vec3& d) {
  const float h = std::sqrt(d.x * d.x + d.z * d.z);
  return {std::atan2(d.x, d.z), std::atan2(-d.y, h)};
}

float wrapPi(float a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

// Small deterministic generator (splitmix64): the same seed gives the same idle motion anywhere.
uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
double uniform01(uint64_t seed, uint64_t k) { return static_cast<double>(mix(seed * 0x100000001B3ull + k) >> 11) * 0x1.0p-53; }

constexpr B kChain[6] = {B::hips, B::spine, B::chest, B::upperChest, B::neck, B::head};
// Gaze shares over the chain per influence, yaw (pitch uses the same), and per-joint limits.
constexpr float kShares[6][6] = {
    {0, 0, 0, 0, 0.45f, 0.55f},          // Auto (resolved before use)
    {0, 0, 0, 0, 0, 0},                  // Eyes
    {0, 0, 0, 0, 0.45f, 0.55f},          // Neck
    {0, 0, 0.1f, 0.15f, 0.35f, 0.4f},    // Shoulder
    {0, 0.15f, 0.15f, 0.15f, 0.25f, 0.3f},  // Waist
    {0.3f, 0.1f, 0.1f, 0.1f, 0.2f, 0.2f},   // Whole
};
constexpr float kYawLimit[6] = {180 * kDeg, 20 * kDeg, 20 * kDeg, 15 * kDeg, 45 * kDeg, 40 * kDeg};
constexpr float kPitchLimit[6] = {10 * kDeg, 10 * kDeg, 8 * kDeg, 6 * kDeg, 30 * kDeg, 35 * kDeg};
constexpr float kEyeYaw = 40 * kDeg, kEyePitch = 30 * kDeg;
constexpr float kEyeFirst = 15 * kDeg;  // the eyes take the first 15 degrees (AsapRealizer)

// Joint limits in normalized space: the largest rotation from the T-pose per bone (degrees).
struct Limit {
  B bone;
  float max_deg;
};
constexpr Limit kLimits[] = {
    {B::spine, 35}, {B::chest, 30}, {B::upperChest, 25}, {B::neck, 50}, {B::head, 50},
    {B::leftLowerArm, 150}, {B::rightLowerArm, 150}, {B::leftLowerLeg, 150}, {B::rightLowerLeg, 150},
    {B::leftHand, 110}, {B::rightHand, 110},
};

}  // namespace

BodyFrame::BodyFrame(const character::Rig& rig, const GestureLexicon& lexicon, BodyOptions options)
    : rig_(rig), lexicon_(lexicon), options_(options) {
  std::vector<int> bone_of_joint(rig.skeleton.parents.size(), -1);
  for (int b = 0; b < character::kHumanBoneCount; ++b)
    if (rig.bone[static_cast<size_t>(b)] >= 0) bone_of_joint[static_cast<size_t>(rig.bone[static_cast<size_t>(b)])] = b;
  for (int b = 0; b < character::kHumanBoneCount; ++b) {
    human_parent_[static_cast<size_t>(b)] = -1;
    tpose_[static_cast<size_t>(b)] = rig.positionOf(character::humanBoneAt(b));
    int j = rig.bone[static_cast<size_t>(b)];
    if (j < 0) continue;
    for (int p = rig.skeleton.parents[static_cast<size_t>(j)]; p >= 0; p = rig.skeleton.parents[static_cast<size_t>(p)]) {
      if (bone_of_joint[static_cast<size_t>(p)] >= 0) {
        human_parent_[static_cast<size_t>(b)] = bone_of_joint[static_cast<size_t>(p)];
        break;
      }
    }
  }
  for (size_t i = 0; i < idle_phase_.size(); ++i) idle_phase_[i] = 2.0 * kPi * uniform01(options_.seed, 1000 + i);
}

void BodyFrame::setPrograms(std::vector<Program> programs) {
  programs_ = std::move(programs);
  std::stable_sort(programs_.begin(), programs_.end(), [](const Program& a, const Program& b) {
    return a.t.start_s != b.t.start_s ? a.t.start_s < b.t.start_s : a.order < b.order;
  });
  // Coarticulation per arm, and walks chained from where the previous one stopped.
  for (int side = 0; side < 2; ++side) {
    const int want = side == 0 ? 1 : -1;
    int prev = -1;
    for (size_t i = 0; i < programs_.size(); ++i) {
      Program& p = programs_[i];
      if (p.kind != ProgramKind::Gesture && p.kind != ProgramKind::Pointing) continue;
      if (p.side != 0 && p.side != want) continue;
      if (prev >= 0) {
        Program& q = programs_[static_cast<size_t>(prev)];
        const double gap = p.t.start_s - q.t.relax_s;
        if (q.cut_s == kNever && gap < kCoarticulate_s && p.t.start_s < q.t.end_s + kCoarticulate_s && p.t.start_s >= q.t.stroke_end_s) {
          q.hold_to_next[side] = true;
          q.hold_until_s[side] = p.t.start_s;
        }
      }
      prev = static_cast<int>(i);
    }
  }
  glm::vec3 at(0.0f);
  float heading = 0.0f;
  for (Program& p : programs_) {
    if (p.kind != ProgramKind::Locomotion) continue;
    p.walk_from = at;
    p.walk_heading_from_rad = heading;
    glm::vec3 d = p.target - at;
    d.y = 0.0f;
    p.walk_heading_rad = glm::length(d) > 0.05f ? heading + wrapPi(std::atan2(d.x, d.z) - heading) : heading;
    p.target.y = 0.0f;
    at = p.target;
    heading = p.walk_heading_rad;
  }
  arm_[0] = arm_[1] = ArmState{};
  arm_[0].from = arm_[0].output = lexicon_.rest();
  arm_[1].from = arm_[1].output = lexicon_.rest();
  gaze_ = GazeState{};
  eye_ = EyeState{};
  head_shift_owner_ = -1;
  head_rest_from_ = head_rest_ = glm::vec3(0.0f);
  for (auto& t : tracked_) t = TrackedRotation{};
  tracked_hips_ = TrackedVector{};
}

void BodyFrame::forward(const character::NormalizedPose& pose, HumanoidFk& out) const {
  for (int b = 0; b < character::kHumanBoneCount; ++b) {
    const auto bu = static_cast<size_t>(b);
    const int p = human_parent_[bu];
    if (rig_.bone[bu] < 0) {
      // Absent bones follow the humanoid parent by the specification's tree.
      auto sp = character::humanBoneParent(character::humanBoneAt(b));
      const int q = sp ? idx(*sp) : -1;
      out.world[bu] = q >= 0 ? out.world[static_cast<size_t>(q)] : glm::quat(1, 0, 0, 0);
      out.position[bu] = q >= 0 ? out.position[static_cast<size_t>(q)] : glm::vec3(0.0f);
      continue;
    }
    if (p < 0) {
      out.world[bu] = pose.rotation[bu];
      out.position[bu] = tpose_[bu] + (b == idx(B::hips) ? pose.hips_offset_m : glm::vec3(0.0f));
    } else {
      const auto pu = static_cast<size_t>(p);
      out.world[bu] = out.world[pu] * pose.rotation[bu];
      out.position[bu] = out.position[pu] + out.world[pu] * (tpose_[bu] - tpose_[pu]);
    }
  }
}

glm::vec3 BodyFrame::headPosition() const {
  if (rig_.has(B::leftEye) && rig_.has(B::rightEye))
    return 0.5f * (fk_.position[static_cast<size_t>(idx(B::leftEye))] + fk_.position[static_cast<size_t>(idx(B::rightEye))]);
  const float s = rig_.height_m / 1.7f;
  return fk_.position[static_cast<size_t>(idx(B::head))] + fk_.world[static_cast<size_t>(idx(B::head))] * glm::vec3(0, 0.09f * s, 0.08f * s);
}

glm::vec3 BodyFrame::targetOf(const Program& p) const {
  if (p.target_character >= 0 && static_cast<size_t>(p.target_character) < heads_.size())
    return heads_[static_cast<size_t>(p.target_character)];
  return p.target;
}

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

glm::vec3 BodyFrame::headMotion(double t) const {
  glm::vec3 sum(0.0f);  // yaw, pitch (+ down), roll (+ right)
  for (const Program& p : programs_) {
    if (p.t.start_s > t) break;
    if (p.kind != ProgramKind::Head) continue;
    const double stop = std::min(p.t.end_s, p.cut_s + kRetract_s);
    if (t >= stop) continue;
    // Key sequence of (time, value) along one axis.
    const float amp = std::clamp(p.amount, 0.05f, 1.0f);
    int axis = 1;
    float a = 20.0f * kDeg * amp;
    bool oscillate = false, hold = false;
    switch (p.head) {
      case HeadMotion::Nod: axis = 1; break;
      case HeadMotion::Shake: axis = 0; a = 24.0f * kDeg * amp; oscillate = true; break;
      case HeadMotion::Waggle: axis = 0; a = 10.0f * kDeg * amp; oscillate = true; break;
      case HeadMotion::Wiggle: axis = 2; a = 8.0f * kDeg * amp; oscillate = true; break;
      case HeadMotion::Tilt: case HeadMotion::TiltRight: axis = 2; a = 22.0f * kDeg * amp; hold = true; break;
      case HeadMotion::TiltLeft: axis = 2; a = -22.0f * kDeg * amp; hold = true; break;
      case HeadMotion::TurnLeft: axis = 0; a = 35.0f * kDeg * amp; hold = true; break;
      case HeadMotion::TurnRight: axis = 0; a = -35.0f * kDeg * amp; hold = true; break;
      case HeadMotion::TurnUp: case HeadMotion::Toss: axis = 1; a = -22.0f * kDeg * amp; hold = p.head == HeadMotion::TurnUp; break;
      case HeadMotion::TurnDown: axis = 1; a = 22.0f * kDeg * amp; hold = true; break;
      case HeadMotion::Orient: axis = 0; a = 0.0f; hold = true; break;
    }
    const PhaseTimes& s = p.t;
    double kt[48];
    float kv[48];
    int n = 0;
    auto key = [&](double time, float value) {
      if (n > 0 && time <= kt[n - 1] + 1e-4) {
        kv[n - 1] = value;
        return;
      }
      if (n < 48) kt[n] = time, kv[n] = value, ++n;
    };
    // Anticipation before a single-direction stroke; an oscillation swings from the centre.
    const float before = oscillate ? 0.0f : -0.12f * a;
    key(s.start_s, 0.0f);
    key(s.ready_s, before);
    key(s.stroke_start_s, before);
    const size_t reps = std::min<size_t>(p.strokes_s.size(), 20);
    // Half or less of a last cycle: its first half only (a nod's way down, a shake's one side),
    // held until the retraction.
    const bool half_last = p.last_cycle01 <= 0.5f;
    for (size_t k = 0; k < reps; ++k) {
      const double sk = p.strokes_s[k];
      key(sk, a);
      const bool last = k + 1 == reps;
      if (oscillate && !(last && half_last)) {
        const double next = k + 1 < reps ? p.strokes_s[k + 1] : s.stroke_end_s;
        key(0.5 * (sk + next), -a);
      } else if (!hold && k + 1 < reps) {
        key(0.5 * (sk + p.strokes_s[k + 1]), -0.1f * a);
      }
    }
    const bool stays = hold || half_last;
    const float after = stays ? a : oscillate ? 0.0f : 0.1f * a;
    key(s.stroke_end_s, after);
    key(s.relax_s, stays ? a : oscillate ? 0.0f : 0.05f * a);
    key(s.end_s, 0.0f);
    auto valueAt = [&](double time) {
      if (time <= kt[0]) return kv[0];
      for (int i = 1; i < n; ++i)
        if (time < kt[i]) return kv[i - 1] + (kv[i] - kv[i - 1]) * ease(phase01(time, kt[i - 1], kt[i]));
      return kv[n - 1];
    };
    float v = t < p.cut_s ? valueAt(t) : valueAt(p.cut_s) * (1.0f - ease((t - p.cut_s) / kRetract_s));
    sum[axis] += v;
  }
  return sum;
}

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

void BodyFrame::clampLimits(character::NormalizedPose& pose) const {
  for (const Limit& l : kLimits) {
    auto& q = pose.rotation[static_cast<size_t>(idx(l.bone))];
    const float angle = body::rotationAngle(q);
    const float max = l.max_deg * kDeg;
    if (angle > max) q = glm::normalize(glm::slerp(glm::quat(1, 0, 0, 0), body::alignHemisphere(q, glm::quat(1, 0, 0, 0)), max / angle));
  }
}

void BodyFrame::frame(double t) {
  character::NormalizedPose& pose = target_;
  pose = character::NormalizedPose();
  ArmPose arm_rest[2];
  restPosture(t, pose, arm_rest);
  float gait = 0.0f;
  locomotion(t, pose, gait);
  // Arms: rest (lexicon) unless a behaviour owns them.
  forward(pose, base_fk_);
  for (int side = 0; side < 2; ++side) {
    const ArmPose a = armTarget(side, t, arm_rest[side], base_fk_);
    // Walking swings the arms on top of whatever holds them (small, additive).
    const B upper = side == 0 ? B::rightUpperArm : B::leftUpperArm;
    const glm::quat swing = pose.rotation[static_cast<size_t>(idx(upper))];
    applyArm(side, a, pose);
    pose.rotation[static_cast<size_t>(idx(upper))] = swing * pose.rotation[static_cast<size_t>(idx(upper))];
  }
  // Pointing far to the side or behind turns the torso.
  for (const Program& p : programs_) {
    if (p.t.start_s > t) break;
    if (p.kind != ProgramKind::Pointing || t >= std::min(p.t.end_s, p.cut_s + kRetract_s)) continue;
    const glm::vec3 d = targetOf(p) - base_fk_.position[static_cast<size_t>(idx(B::upperChest))];
    const float az = std::atan2(d.x, d.z);
    const float excess = std::abs(az) > 50 * kDeg ? az - std::copysign(50 * kDeg, az) : 0.0f;
    if (excess == 0.0f) continue;
    float w = t < p.t.ready_s ? ease(phase01(t, p.t.start_s, p.t.ready_s))
              : t < p.t.relax_s ? 1.0f : 1.0f - ease(phase01(t, p.t.relax_s, p.t.end_s));
    if (t >= p.cut_s) w *= 1.0f - ease((t - p.cut_s) / kRetract_s);
    const float turn = std::clamp(excess, -70 * kDeg, 70 * kDeg) * w;
    for (B b : {B::spine, B::chest, B::upperChest})
      pose.rotation[static_cast<size_t>(idx(b))] = glm::angleAxis(turn / 3.0f, glm::vec3(0, 1, 0)) * pose.rotation[static_cast<size_t>(idx(b))];
  }
  // Head: the rest direction (headDirectionShift), then head gestures on top.
  int shift = -1;
  for (size_t i = 0; i < programs_.size(); ++i) {
    if (programs_[i].t.start_s > t) break;
    if (programs_[i].kind == ProgramKind::HeadDirectionShift) shift = static_cast<int>(i);
  }
  if (shift != head_shift_owner_) {
    head_shift_owner_ = shift;
    head_rest_from_ = head_rest_;
  }
  if (shift >= 0) {
    const Program& p = programs_[static_cast<size_t>(shift)];
    glm::vec3 want(p.head_yaw_rad, p.head_pitch_rad, p.head_roll_rad);
    if (!p.by_angles) {
      forward(pose, base_fk_);
      const glm::vec3 d = targetOf(p) - base_fk_.position[static_cast<size_t>(idx(B::head))];
      const glm::vec2 yp = yawPitchOf(d);
      want = glm::vec3(std::clamp(yp.x, -60 * kDeg, 60 * kDeg), std::clamp(yp.y, -35 * kDeg, 35 * kDeg), 0.0f);
    }
    head_rest_ = head_rest_from_ + (want - head_rest_from_) * ease(phase01(t, p.t.start_s, p.t.end_s));
  }
  const glm::vec3 motion = headMotion(t) + head_rest_;
  if (motion != glm::vec3(0.0f)) {
    pose.rotation[static_cast<size_t>(idx(B::neck))] = yawPitchRoll(0.4f * motion.x, 0.4f * motion.y, 0.4f * motion.z) * pose.rotation[static_cast<size_t>(idx(B::neck))];
    pose.rotation[static_cast<size_t>(idx(B::head))] = yawPitchRoll(0.6f * motion.x, 0.6f * motion.y, 0.6f * motion.z) * pose.rotation[static_cast<size_t>(idx(B::head))];
  }
  // Gaze over the chain, then idle where nothing owns the head.
  forward(pose, base_fk_);
  float gaze_w = 0.0f;
  gaze(t, pose, base_fk_, gaze_w);
  float head_w = 0.0f;
  for (const Program& p : programs_) {
    if (p.t.start_s > t) break;
    if (p.kind == ProgramKind::Head && t < p.t.end_s + 0.3) head_w = std::max(head_w, 1.0f - ease(phase01(t, p.t.end_s, p.t.end_s + 0.3)));
  }
  idle(t, pose, 1.0f - std::max(gaze_w, head_w), gait);
  clampLimits(pose);

  // Bounded speed and acceleration, then the eyes on the final head.
  const float frame_s = static_cast<float>(1.0 / options_.fps);
  const MotionBounds body{18.0f * kDeg * 30.0f * frame_s, 6.5f * kDeg * 900.0f * frame_s * frame_s};
  const MotionBounds eye{33.0f * kDeg * 30.0f * frame_s, 0.0f};
  for (int b = 0; b < character::kHumanBoneCount; ++b) {
    const auto bu = static_cast<size_t>(b);
    if (b == idx(B::leftEye) || b == idx(B::rightEye)) continue;
    out_.rotation[bu] = options_.filter ? trackStep(tracked_[bu], pose.rotation[bu], body) : pose.rotation[bu];
  }
  out_.hips_offset_m = options_.filter ? trackStep(tracked_hips_, pose.hips_offset_m, 0.1f, 0.01f) : pose.hips_offset_m;
  forward(out_, fk_);
  eyes(t, target_);
  for (B eye_b : {B::leftEye, B::rightEye}) {
    const auto bu = static_cast<size_t>(idx(eye_b));
    out_.rotation[bu] = options_.filter ? trackStep(tracked_[bu], target_.rotation[bu], eye) : target_.rotation[bu];
  }
  forward(out_, fk_);
}

}  // namespace anima::realizer
