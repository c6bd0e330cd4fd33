#pragma once
// A deterministic test animation for a character: every humanoid bone swings on its own
// sinusoid, the hips bob and sway, and every morph target of every morphing mesh pulses with its
// own phase. Used by the writer, BVH and oracle tests.

#include <cmath>

#include "character/animation.h"

namespace anima::character::test {

inline Animation testAnimation(const Character& c, double seconds = 2.0, double fps = 30.0) {
  Animation a;
  a.name = "test";
  a.fps = fps;
  a.frames = static_cast<size_t>(std::lround(seconds * fps)) + 1;
  for (int b = 0; b < kHumanBoneCount; ++b) {
    if (c.humanoid[static_cast<size_t>(b)] >= 0) a.joints.push_back(c.humanoid[static_cast<size_t>(b)]);
  }
  a.translation_joint = c.bone(HumanBone::hips);
  for (size_t f = 0; f < a.frames; ++f) {
    const float t = static_cast<float>(a.timeOf(f));
    for (size_t k = 0; k < a.joints.size(); ++k) {
      const float ph = 0.7f * static_cast<float>(k);
      const glm::vec3 axis = glm::normalize(glm::vec3(std::sin(ph), std::cos(1.3f * ph), 0.5f + 0.4f * std::sin(2.1f * ph)));
      const float angle = 0.6f * std::sin(2.0f * t + ph);
      const glm::quat rest = c.joints[static_cast<size_t>(a.joints[k])].rotation;
      a.rotations.push_back(glm::normalize(rest * glm::angleAxis(angle, axis)));
    }
    if (a.translation_joint >= 0) {
      const glm::vec3 rest = c.joints[static_cast<size_t>(a.translation_joint)].translation;
      a.translations.push_back(rest + glm::vec3(0.05f * std::sin(1.5f * t), 0.03f * std::sin(3.0f * t), 0.02f * t));
    }
  }
  if (a.translation_joint < 0) a.translations.clear();
  for (size_t m = 0; m < c.meshes.size(); ++m) {
    const size_t n = c.meshes[m].target_names.size();
    if (n == 0) continue;
    MeshWeightTrack tr;
    tr.mesh = static_cast<int>(m);
    for (size_t f = 0; f < a.frames; ++f) {
      const float t = static_cast<float>(a.timeOf(f));
      for (size_t k = 0; k < n; ++k) tr.weights.push_back(0.5f + 0.5f * std::sin(3.0f * t + 0.37f * static_cast<float>(k)));
    }
    a.morphs.push_back(std::move(tr));
  }
  return a;
}

}  // namespace anima::character::test
