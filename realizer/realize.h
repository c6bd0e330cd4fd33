#pragma once
// `anima realize` as a library call: solved plans in, a sampled animation of the character out,
// on a virtual clock (deterministic: the same plans, character and seed give the same frames).
// Frame i is at i / fps seconds of the realizer clock.

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "character/animation.h"
#include "character/character.h"
#include "character/combine.h"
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
  const speech::SynthesizedSpeechTiming* tts = nullptr;  // the session's voice: lip sync from its phones, audio out
  const speech::PrerecordedSpeechTiming* recorded = nullptr;  // recordings (`<speech ref>`): played, their visemes used
  // Called now and then with the fraction done (0..1), e.g. for a progress bar; may be empty.
  void (*progress)(double done01, void* user) = nullptr;
  void* progress_user = nullptr;
};

// One sampled viseme key of the timeline.
struct VisemeEvent {
  double time_s = 0.0;
  std::string viseme;  // Oculus name: sil, PP, FF, ..., ou
};

// One character of the run in the animation.
struct CharacterTrack {
  std::string id;
  std::vector<int> humanoid_joints;  // per humanoid bone (kHumanBoneCount): index into animation.joints, -1 = absent
  std::vector<int> morph_tracks;     // indices into animation.morphs
  int hips_translation = -1;         // -1: animation.translations; k: animation.more_translations[k]
  std::vector<VisemeEvent> visemes;
};

// A speech's audio on the realizer clock.
struct SpeechClip {
  std::shared_ptr<const speech::SpeechAudio> audio;
  double start_s = 0.0;
  double cut_s = kNever;  // interrupted: silent from here
  int character = 0;
};

struct Realized {
  character::Animation animation;            // every character's joints, hips translation, morph weights
  // Several characters: the file holds one placed copy of the character per id.
  std::optional<character::CombinedCharacter> combined;
  std::vector<CharacterTrack> tracks;        // one per character, in order of first appearance
  std::vector<int> humanoid_joints;          // the first character's (tracks[0].humanoid_joints)
  std::vector<VisemeEvent> visemes;          // the first character's
  std::vector<SpeechClip> audio;             // what the voice said, when a voice spoke
  double duration_s = 0.0;
  int realized = 0;                          // behaviours realized
  std::vector<std::string> characters;

  // The character the GLB is written with: the copies when there are several, else `one`.
  const character::Character& fileCharacter(const character::Character& one) const {
    return combined ? combined->character : one;
  }
};

// The programs of character `index` of a compiled run, targets moved into that character's
// frame (a character placed at `position_m` in the scene).
std::vector<Program> programsFor(const CompiledRun& run, int index, const glm::vec3& position_m);
// The face plan of character `index`: its face programs, the visemes of its speeches (also
// appended to `out_visemes` when given) and, with idle, its blinks over duration_s.
// A live run keeps each speech's visemes across compilations (`cache`, optional: keyed by the
// speech and its planned times, so a speech planned again differently is made again).
struct VisemeCache {
  std::unordered_map<std::string, std::vector<face::VisemeKey>> keys;
};
FacePlan facePlanFor(const CompiledRun& run, int index, double duration_s, uint64_t seed, bool idle,
                     std::vector<VisemeEvent>* out_visemes, VisemeCache* cache = nullptr);

// Both, for a character at the scene's origin, ready for CharacterFrame::setPlan (a live session
// or a benchmark builds one per character).
struct CharacterPlan {
  std::vector<Program> programs;
  FacePlan face;
};
CharacterPlan planCharacter(const CompiledRun& run, int index, double duration_s, bool idle, uint64_t seed);

// Realizes every started plan on `character`. Problems (a lexeme read as another, a behaviour
// nothing can realize) are reported into `diagnostics` as warnings. Empty plans give one frame.
Realized realize(const std::vector<scheduler::BlockPlan>& plans, const character::Character& character,
                 const RealizeOptions& options, markup::Diagnostics& diagnostics);

}  // namespace anima::realizer
