#pragma once
// One character's body, frame by frame: the active programs write channel targets (each arm's
// pose, head motion, gaze angles and eye aim, torso, legs and root), the idle layer fills the
// parts no behaviour owns, joint limits clamp, and the motion filter bounds speed and
// acceleration. Everything is in normalized humanoid space (character/rig.h).
//
// Frames must be asked for in increasing time, one per 1/fps: parts keep state (where a hand was
// when a new gesture took it over, the filter's velocities). After construction nothing
// allocates.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "character/rig.h"
#include "realizer/behaviors/gesture_lexicon.h"
#include "realizer/behaviors/program.h"
#include "realizer/frame/motion_filter.h"

namespace anima::realizer {

struct BodyOptions {
  double fps = 30.0;
  bool idle = true;        // breathing, saccades, head drift, weight shift
  uint64_t seed = 1;       // the idle layer's choices
  bool filter = true;      // the speed/acceleration bounds (tests switch it off to see raw targets)
};

// The humanoid seen in the character frame: per bone its rotation G (character axes) and
// position (metres) for a normalized pose. Bones the rig lacks copy their parent.
struct HumanoidFk {
  std::array<glm::quat, character::kHumanBoneCount> world;
  std::array<glm::vec3, character::kHumanBoneCount> position;
};

class BodyFrame {
 public:
  BodyFrame(const character::Rig& rig, const GestureLexicon& lexicon, BodyOptions options);

  // Programs of this character, any order (sorted here). Resets the frame state.
  void setPrograms(std::vector<Program> programs);
  // The same, live: the programs of a run that grew (new blocks, an interruption) replace the
  // old ones and the frame goes on from where it is (each part keeps its owner and its motion).
  void updatePrograms(std::vector<Program> programs);

  // Head positions of the other characters of the run, in this character's frame (for gaze and
  // pointing targets that name a character). Index = character index.
  void setCharacterHeads(std::span<const glm::vec3> heads_m) { heads_.assign(heads_m.begin(), heads_m.end()); }

  // The pose at t_s (seconds on the realizer clock).
  void frame(double t_s);

  const character::NormalizedPose& pose() const { return out_; }
  const HumanoidFk& fk() const { return fk_; }
  // Vertical eye angle (radians, + down) for the eyelids.
  float eyePitch() const { return eye_pitch_rad_; }
  // Eye midpoint in the character frame after the frame.
  glm::vec3 headPosition() const;
  const character::Rig& rig() const { return rig_; }

  // Normalized forward kinematics of a pose (character frame).
  void forward(const character::NormalizedPose& pose, HumanoidFk& out) const;

 private:
  struct ArmState {
    int owner = -1;           // index into programs_
    ArmPose from;             // right-arm space: where the arm was when the owner took over
    ArmPose output;           // right-arm space: last frame's pose
  };
  struct GazeAngles {
    std::array<glm::vec2, 6> yaw_pitch{};  // hips, spine, chest, upperChest, neck, head (radians)
  };
  struct GazeState {
    int owner = -1;
    GazeAngles from, output, rest;
    glm::vec3 rest_target{0.0f};
    bool rest_has_target = false;
  };
  struct EyeState {
    glm::vec3 from_dir{0.0f, 0.0f, 1.0f};  // head frame, when the current aim began
    glm::vec3 to_dir{0.0f, 0.0f, 1.0f};
    double since_s = 0.0, duration_s = 0.0;
    glm::vec3 output_dir{0.0f, 0.0f, 1.0f};
    int aim_key = -2;                      // which aim is active: -1 idle, program index otherwise
    double next_saccade_s = 0.0;
    glm::vec2 idle_offset{0.0f};           // yaw, pitch of the idle saccade target (radians)
  };

  void preparePrograms(std::vector<Program> programs);
  ArmPose armTarget(int side, double t, const ArmPose& rest, const HumanoidFk& base_fk);
  ArmPose programArm(const Program& p, int side, double t, const ArmPose& from, const ArmPose& rest,
                     const HumanoidFk& base_fk) const;
  ArmPose pointingPose(const Program& p, int side, const HumanoidFk& base_fk) const;
  glm::vec3 headMotion(double t) const;
  void restPosture(double t, character::NormalizedPose& pose, ArmPose (&arm_rest)[2]);
  void locomotion(double t, character::NormalizedPose& pose, float& out_gait);
  void idle(double t, character::NormalizedPose& pose, float head_free, float gait);
  GazeAngles gazeAnglesFor(const Program& p, const HumanoidFk& base_fk) const;
  void gaze(double t, character::NormalizedPose& pose, const HumanoidFk& base_fk, float& out_weight);
  void eyes(double t, character::NormalizedPose& pose);
  void applyArm(int side, const ArmPose& right_space, character::NormalizedPose& pose) const;
  glm::vec3 targetOf(const Program& p) const;
  void clampLimits(character::NormalizedPose& pose) const;

  const character::Rig& rig_;
  const GestureLexicon& lexicon_;
  BodyOptions options_;
  std::vector<Program> programs_;
  std::vector<glm::vec3> heads_;
  std::array<int, character::kHumanBoneCount> human_parent_{};
  std::array<glm::vec3, character::kHumanBoneCount> tpose_{};  // character frame

  // Frame state
  ArmState arm_[2];            // 0 right, 1 left
  GazeState gaze_;
  EyeState eye_;
  int head_shift_owner_ = -1;
  glm::vec3 head_rest_from_{0.0f}, head_rest_{0.0f};  // yaw, pitch, roll
  glm::vec3 root_position_{0.0f};
  float root_heading_ = 0.0f;
  std::array<TrackedRotation, character::kHumanBoneCount> tracked_{};
  TrackedVector tracked_hips_;
  character::NormalizedPose target_, out_;
  HumanoidFk fk_, base_fk_;
  float eye_pitch_rad_ = 0.0f;
  std::array<double, 8> idle_phase_{};
};

}  // namespace anima::realizer
