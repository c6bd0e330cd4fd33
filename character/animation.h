#pragma once
// A sampled animation for export: per-frame local joint rotations, one joint's translation
// (the hips) and per-mesh morph weights, at a fixed frame rate. Frame i is at i / fps seconds;
// frame 0 is at clock 0 (DESIGN.md, Realized output).

#include <cstddef>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "character/character.h"
#include "character/error.h"

namespace anima::character {

struct MeshWeightTrack {
  int mesh = -1;                  // index into Character::meshes
  std::vector<float> weights;     // frame-major: weights[f * target_count + t], each in [0,1]
};

struct Animation {
  std::string name = "anima";
  double fps = 30.0;              // frames per second, > 0
  size_t frames = 0;              // >= 1 to write anything
  std::vector<int> joints;        // joints whose rotation is driven (indices into Character::joints)
  std::vector<glm::quat> rotations;  // frame-major: rotations[f * joints.size() + k], local, unit
  int translation_joint = -1;     // joint whose translation is driven (usually hips), -1 = none
  std::vector<glm::vec3> translations;  // one per frame, local, metres
  std::vector<MeshWeightTrack> morphs;
  // More joints whose translation is driven (the hips of further character copies): one value
  // per frame each, local, metres. Not evaluated by sampleAnimation; written like `translations`.
  struct TranslationTrack {
    int joint = -1;
    std::vector<glm::vec3> values;
  };
  std::vector<TranslationTrack> more_translations;

  double timeOf(size_t frame) const { return static_cast<double>(frame) / fps; }
};

// Checks sizes and indices against the character (BadAnimation with the reason).
Status validateAnimation(const Character& character, const Animation& animation);

// Our own evaluation of the written animation at time t seconds (linear interpolation between
// frames, slerp for rotations, clamped at both ends): what a glTF viewer must also compute.
// out_rotations has joints.size() entries; out_weights[m] one per target of morphs[m].
void sampleAnimation(const Animation& animation, const Character& character, double t_s,
                     std::vector<glm::quat>& out_rotations, glm::vec3& out_translation,
                     std::vector<std::vector<float>>& out_weights);

}  // namespace anima::character
