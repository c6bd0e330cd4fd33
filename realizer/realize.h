#pragma once
// `anima realize` as a library call: solved plans in, a sampled animation of the character out,
// on a virtual clock (deterministic: the same plans, character and seed give the same frames).
// Frame i is at i / fps seconds of the realizer clock.

#include <cstdint>
#include <string>
#include <vector>

#include "character/animation.h"
#include "character/character.h"
#include "character/rig.h"
#include "markup/diagnostics.h"
#include "realizer/behaviors/compile.h"
#include "realizer/behaviors/gesture_lexicon.h"
#include "realizer/frame/character_frame.h"
#include "scheduler/plan.h"
#include "scheduler/scene.h"

namespace anima::realizer {

struct RealizeOptions {
  double fps = 30.0;
  bool idle = true;
  uint64_t seed = 1;
  const GestureLexicon* lexicon = nullptr;  // nullptr: the built-in lexicon
  const scheduler::Scene* scene = nullptr;  // nullptr: the default scene
  double max_duration_s = 3600.0;           // longer runs are cut here, with a warning
  // Called now and then with the fraction done (0..1), e.g. for a progress bar; may be empty.
  void (*progress)(double done01, void* user) = nullptr;
  void* progress_user = nullptr;
};

// One sampled viseme key of the timeline.
struct VisemeEvent {
  double time_s = 0.0;
  std::string viseme;  // Oculus name: sil, PP, FF, ..., ou
};

struct Realized {
  character::Animation animation;            // the character's joints, hips translation, morph weights
  std::vector<int> humanoid_joints;          // per humanoid bone (kHumanBoneCount), its index in animation.joints or -1
  std::vector<VisemeEvent> visemes;
  double duration_s = 0.0;
  int realized = 0;                          // behaviours realized
  std::vector<std::string> characters;
};

// What one character of a compiled run does: its programs (plan order) and its face plan (face
// programs, viseme keys from its speeches cut where a speech is interrupted, and, when idle, blinks
// over [0, duration_s] from `seed`), ready for CharacterFrame::setPlan. realize() uses it for
// character 0; a live session or a benchmark builds one per character.
struct CharacterPlan {
  std::vector<Program> programs;
  FacePlan face;
};
CharacterPlan planCharacter(const CompiledRun& run, int character, double duration_s, bool idle, uint64_t seed);

// Realizes every started plan on `character`. Problems (a lexeme read as another, a behaviour
// nothing can realize) are reported into `diagnostics` as warnings. Empty plans give one frame.
Realized realize(const std::vector<scheduler::BlockPlan>& plans, const character::Character& character,
                 const RealizeOptions& options, markup::Diagnostics& diagnostics);

}  // namespace anima::realizer
