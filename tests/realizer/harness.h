#pragma once
// Realizes markup on a character and samples the result as a viewer would: per frame, the
// model-space position and rotation of every humanoid bone (FK of the animation's local
// rotations over the rest pose), in the character frame.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "body/fk.h"
#include "character/default_character.h"
#include "character/rig.h"
#include "realizer/realize.h"
#include "realizer/session.h"

namespace anima::test {

using character::HumanBone;

struct Sampled {
  realizer::Realized realized;
  character::Rig rig;
  markup::Diagnostics diagnostics;
  std::vector<scheduler::BlockPlan> plans;
  double fps = 30.0;
  // [frame][bone]: character-frame position (m) and rotation of each humanoid bone.
  std::vector<std::vector<glm::vec3>> position;
  std::vector<std::vector<glm::quat>> rotation;
  // [frame][bone]: local rotation (parent space) of each humanoid bone, identity when absent.
  std::vector<std::vector<glm::quat>> local;

  size_t frames() const { return position.size(); }
  size_t frameAt(double t_s) const { return static_cast<size_t>(std::lround(t_s * fps)); }
  glm::vec3 pos(size_t f, HumanBone b) const { return position[f][static_cast<size_t>(b)]; }
  glm::quat rot(size_t f, HumanBone b) const { return rotation[f][static_cast<size_t>(b)]; }
  // Position of bone b in the frame of bone `frame_bone` (e.g. a hand in the chest's frame).
  glm::vec3 relative(size_t f, HumanBone b, HumanBone frame_bone) const {
    return glm::conjugate(rot(f, frame_bone)) * (pos(f, b) - pos(f, frame_bone));
  }
  // Sync time (realizer clock) of behaviour id's point key in the first plan that has it.
  double sync(const std::string& behavior, const std::string& key) const {
    for (const auto& p : plans) {
      double t = p.timeOf(behavior, key);
      if (!std::isnan(t)) return p.start_s + t;
    }
    return std::nan("");
  }
};

inline Sampled realizeOn(const character::Character& ch, const std::string& markup, realizer::RealizeOptions options = {},
                         const scheduler::Scene* scene = nullptr) {
  Sampled s;
  realizer::SessionOptions so;
  if (scene) so.scene = *scene;
  if (options.lexicon) so.lexemes = std::make_shared<realizer::LexemeResolver>(*options.lexicon);
  realizer::Session session(so);
  options.scene = &so.scene;
  session.submit(markup, "test.bml", ".", 0.0);
  s.plans = session.plans();
  s.realized = realizer::realize(s.plans, ch, options, s.diagnostics);
  s.rig = character::buildRig(ch);
  s.fps = s.realized.animation.fps;
  const auto& a = s.realized.animation;
  const size_t nj = s.rig.skeleton.rest_local.size();
  std::vector<body::Transform> local(nj), model(nj);
  const glm::quat frame_inv = glm::conjugate(s.rig.frame);
  for (size_t f = 0; f < a.frames; ++f) {
    local = s.rig.skeleton.rest_local;
    for (size_t k = 0; k < a.joints.size(); ++k) local[static_cast<size_t>(a.joints[k])].rotation = a.rotations[f * a.joints.size() + k];
    if (a.translation_joint >= 0) local[static_cast<size_t>(a.translation_joint)].translation = a.translations[f];
    body::localToModel(s.rig.skeleton.parents, local, body::Transform{}, model);
    std::vector<glm::vec3> pos(character::kHumanBoneCount, glm::vec3(0.0f));
    std::vector<glm::quat> rot(character::kHumanBoneCount, glm::quat(1, 0, 0, 0));
    std::vector<glm::quat> loc(character::kHumanBoneCount, glm::quat(1, 0, 0, 0));
    for (int b = 0; b < character::kHumanBoneCount; ++b) {
      const int j = s.rig.bone[static_cast<size_t>(b)];
      if (j < 0) continue;
      pos[static_cast<size_t>(b)] = frame_inv * model[static_cast<size_t>(j)].translation;
      rot[static_cast<size_t>(b)] = frame_inv * model[static_cast<size_t>(j)].rotation;
      loc[static_cast<size_t>(b)] = local[static_cast<size_t>(j)].rotation;
    }
    s.position.push_back(std::move(pos));
    s.rotation.push_back(std::move(rot));
    s.local.push_back(std::move(loc));
  }
  return s;
}

inline Sampled realizeDefault(const std::string& markup, realizer::RealizeOptions options = {},
                              const scheduler::Scene* scene = nullptr) {
  return realizeOn(character::defaultCharacter(), markup, options, scene);
}

inline std::string bml(const std::string& body, const std::string& id = "bml1") {
  return "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"" + id + "\" characterId=\"anima\">" + body + "</bml>";
}

// Rotation angle in degrees; atan2 keeps precision near zero, where acos(w) does not.
inline float angleDeg(const glm::quat& q) {
  const float s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  return 2.0f * std::atan2(s, std::abs(q.w)) * 57.2957795f;
}

inline float angleBetweenDeg(glm::vec3 a, glm::vec3 b) {
  a = glm::normalize(a), b = glm::normalize(b);
  return std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f)) * 57.2957795f;
}

inline glm::vec3 rotvec(glm::quat q) {
  if (q.w < 0) q = -q;
  glm::vec3 v(q.x, q.y, q.z);
  const float s = glm::length(v);
  if (s < 1e-9f) return glm::vec3(0.0f);
  return v * (2.0f * std::atan2(s, q.w) / s);
}

// Maxima of a series that rise above the preceding minimum and fall below them again by more
// than threshold (hysteresis, so plateaus and noise do not count).
inline int countPeaks(const std::vector<float>& v, float threshold) {
  if (v.empty()) return 0;
  int peaks = 0;
  bool seeking_max = false;
  float lo = v[0], hi = v[0];
  for (float x : v) {
    if (seeking_max) {
      hi = std::max(hi, x);
      if (x < hi - threshold) ++peaks, seeking_max = false, lo = x;
    } else {
      lo = std::min(lo, x);
      if (x > lo + threshold) seeking_max = true, hi = x;
    }
  }
  return peaks;
}

}  // namespace anima::test
