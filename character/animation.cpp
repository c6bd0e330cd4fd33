// Animation validation and sampling (glTF 2.0 Appendix C: LINEAR interpolation, slerp for
// rotations; times before the first or after the last key clamp).

#include "character/animation.h"

#include <cmath>
#include <string>

namespace anima::character {

Status validateAnimation(const Character& c, const Animation& a) {
  auto bad = [](const std::string& why) { return CharacterError{ErrorCode::BadAnimation, why}; };
  if (!(a.fps > 0.0) || !std::isfinite(a.fps)) return bad("fps must be positive");
  if (a.frames == 0) return bad("animation has no frames");
  for (int j : a.joints) {
    if (j < 0 || static_cast<size_t>(j) >= c.joints.size()) return bad("joint index " + std::to_string(j) + " out of range");
  }
  if (a.rotations.size() != a.frames * a.joints.size()) return bad("rotations must be frames x joints");
  if (a.translation_joint >= 0) {
    if (static_cast<size_t>(a.translation_joint) >= c.joints.size()) return bad("translation joint out of range");
    if (a.translations.size() != a.frames) return bad("translations must have one entry per frame");
  }
  for (const auto& t : a.more_translations) {
    if (t.joint < 0 || static_cast<size_t>(t.joint) >= c.joints.size()) return bad("translation joint out of range");
    if (t.values.size() != a.frames) return bad("translations must have one entry per frame");
  }
  for (const MeshWeightTrack& m : a.morphs) {
    if (m.mesh < 0 || static_cast<size_t>(m.mesh) >= c.meshes.size()) return bad("morph track mesh out of range");
    const size_t targets = c.meshes[static_cast<size_t>(m.mesh)].target_names.size();
    if (targets == 0) return bad("morph track for a mesh without targets");
    if (m.weights.size() != a.frames * targets) return bad("morph weights must be frames x targets");
  }
  return Ok{};
}

void sampleAnimation(const Animation& a, const Character& c, double t_s, std::vector<glm::quat>& out_rotations,
                     glm::vec3& out_translation, std::vector<std::vector<float>>& out_weights) {
  const double last = static_cast<double>(a.frames - 1);
  double x = t_s * a.fps;
  x = x < 0.0 ? 0.0 : (x > last ? last : x);
  const size_t f0 = static_cast<size_t>(std::floor(x));
  const size_t f1 = f0 + 1 < a.frames ? f0 + 1 : f0;
  const float u = static_cast<float>(x - static_cast<double>(f0));
  const size_t nj = a.joints.size();
  out_rotations.resize(nj);
  for (size_t k = 0; k < nj; ++k) {
    out_rotations[k] = glm::normalize(glm::slerp(a.rotations[f0 * nj + k], a.rotations[f1 * nj + k], u));
  }
  out_translation = glm::vec3(0.0f);
  if (a.translation_joint >= 0) out_translation = glm::mix(a.translations[f0], a.translations[f1], u);
  out_weights.resize(a.morphs.size());
  for (size_t m = 0; m < a.morphs.size(); ++m) {
    const size_t nt = c.meshes[static_cast<size_t>(a.morphs[m].mesh)].target_names.size();
    out_weights[m].resize(nt);
    for (size_t t = 0; t < nt; ++t) {
      const float w0 = a.morphs[m].weights[f0 * nt + t];
      const float w1 = a.morphs[m].weights[f1 * nt + t];
      out_weights[m][t] = w0 + (w1 - w0) * u;
    }
  }
}

}  // namespace anima::character
