// The body frame: programs sorted, the normalized forward kinematics, head motion, and the
// frame itself (posture, walk, arms, head, gaze, idle, limits, the motion filter, the eyes).
// Gaze after Pejsa et al. (2015) and SmartBody's gaze controller (shares over the chain, the eyes
// first, per-joint limits); saccades after Lee, Badler & Badler (2002), "Eyes Alive" (amplitude,
// direction and interval statistics, duration 25 ms + 2.4 ms/deg); gesture phases after McNeill
// (1992) with AsapRealizer's phase filling (preparation from the current pose, holds, retraction
// to rest); head nods and shakes as key sequences with anticipation and follow-through (Lasseter
// 1987). Numbers are in shared/reference/realization.md.

#include "realizer/frame/body_frame.h"

#include <algorithm>
#include <cmath>

#include "body/transform.h"
#include "realizer/frame/detail/body_math.h"

namespace anima::realizer {

using namespace body_detail;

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
  preparePrograms(std::move(programs));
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

void BodyFrame::updatePrograms(std::vector<Program> programs) {
  // A program is the same one when its id and start are: owners are found again by those.
  struct Identity {
    std::string id;
    double start_s = 0.0;
  };
  auto identity = [&](int owner) {
    return owner >= 0 ? Identity{programs_[static_cast<size_t>(owner)].id, programs_[static_cast<size_t>(owner)].t.start_s} : Identity{};
  };
  const Identity arms[2] = {identity(arm_[0].owner), identity(arm_[1].owner)};
  const Identity gaze = identity(gaze_.owner), shift = identity(head_shift_owner_), aim = identity(eye_.aim_key);
  preparePrograms(std::move(programs));
  auto find = [&](int old_owner, const Identity& who) {
    if (old_owner < 0) return old_owner;  // -1 none, -2/-3 the eyes' idle states
    auto it = std::lower_bound(programs_.begin(), programs_.end(), who.start_s,
                               [](const Program& p, double t) { return p.t.start_s < t; });
    for (; it != programs_.end() && it->t.start_s == who.start_s; ++it)
      if (it->id == who.id) return static_cast<int>(it - programs_.begin());
    return -1;
  };
  for (int side = 0; side < 2; ++side) arm_[side].owner = find(arm_[side].owner, arms[side]);
  gaze_.owner = find(gaze_.owner, gaze);
  head_shift_owner_ = find(head_shift_owner_, shift);
  eye_.aim_key = find(eye_.aim_key, aim);
}

void BodyFrame::preparePrograms(std::vector<Program> programs) {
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
