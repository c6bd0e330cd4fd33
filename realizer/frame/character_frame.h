#pragma once
// One character, one frame: the body (BodyFrame) and the face (face::FaceFrameJob) evaluated at
// the same clock time, the face channels bound to the character's morph targets (or its jaw
// bone), and the result as a normalized pose plus one weight per morph target.
//
// Built once per character per run (or per live session); after that a frame allocates nothing.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "character/character.h"
#include "character/rig.h"
#include "face/face_frame.h"
#include "realizer/behaviors/gesture_lexicon.h"
#include "realizer/behaviors/program.h"
#include "realizer/frame/body_frame.h"

namespace anima::realizer {

// What the face of one character does over a run: its compiled programs (sorted by start),
// its viseme keys (sorted) and its blink starts.
struct FacePlan {
  std::vector<face::FaceProgram> programs;
  std::vector<face::VisemeKey> visemes;
  std::vector<double> blinks;
};

// Where each face channel (52 ARKit shapes, then the 15 visemes) goes on a character.
struct MorphSlot {
  uint16_t channel = 0;   // 0..51 ARKit, 52..66 visemes
  uint32_t slot = 0;      // index into the flat morph-weight array (meshes with targets, in order)
  float weight01 = 1.0f;
};

class CharacterFrame {
 public:
  CharacterFrame(const character::Character& character, const GestureLexicon& lexicon, BodyOptions options);

  void setPlan(std::vector<Program> body, FacePlan face);
  // Live: a grown plan replaces the old one; the frame goes on from where it is.
  void updatePlan(std::vector<Program> body, FacePlan face);
  void setCharacterHeads(std::span<const glm::vec3> heads_m) { body_.setCharacterHeads(heads_m); }

  void frame(double t_s);

  const character::NormalizedPose& pose() const { return pose_; }
  const face::FaceWeights& faceWeights() const { return face_; }
  // Morph weights of every mesh that has targets, meshes in file order, each mesh's targets in
  // order (mesh_offsets() tells where each starts).
  std::span<const float> morphWeights() const { return morphs_; }
  const std::vector<std::pair<int, uint32_t>>& meshOffsets() const { return mesh_offsets_; }
  const character::Rig& rig() const { return rig_; }
  const BodyFrame& body() const { return body_; }
  const FacePlan& facePlan() const { return face_plan_; }
  // Face channels some behaviour drove above 0.05 that the character cannot show.
  std::vector<uint16_t> missingChannels() const;

 private:
  void setFacePlan(FacePlan face);
  character::Rig rig_;
  BodyFrame body_;
  FacePlan face_plan_;
  std::vector<MorphSlot> slots_;
  std::vector<std::pair<int, uint32_t>> mesh_offsets_;  // (mesh, first slot)
  std::vector<float> morphs_, rest_morphs_;
  std::array<bool, face::kArkitCount + face::kVisemeCount> bound_{};
  std::array<bool, face::kArkitCount + face::kVisemeCount> used_{};
  std::array<bool, face::kArkitCount> eye_look_{};  // the eyeLook* shapes: the eye bones do them
  int jaw_bone_ = -1;  // jawOpen drives the jaw when no morph does
  size_t viseme_cursor_ = 0;
  face::FaceWeights face_;
  character::NormalizedPose pose_;
};

}  // namespace anima::realizer
