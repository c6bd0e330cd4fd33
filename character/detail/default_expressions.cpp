// The default character's VRM 1.0 expression presets (expressions.md), bound to its ARKit and
// viseme morphs along the lines of vocabularies.md §2 and §6 (EMFACS prototypes, suggested).

#include <string>
#include <utility>

#include "character/detail/default_parts.h"

namespace anima::character::detail {

std::vector<Expression> defaultExpressions(const Mesh& head, int head_mesh) {
  using Binds = std::vector<std::pair<std::string, float>>;
  const std::vector<std::pair<std::string, Binds>> table = {
      {"happy", {{"mouthSmileLeft", 1.0f}, {"mouthSmileRight", 1.0f}, {"cheekSquintLeft", 0.6f}, {"cheekSquintRight", 0.6f}}},
      {"angry", {{"browDownLeft", 1.0f}, {"browDownRight", 1.0f}, {"eyeSquintLeft", 0.5f}, {"eyeSquintRight", 0.5f},
                 {"noseSneerLeft", 0.4f}, {"noseSneerRight", 0.4f}}},
      {"sad", {{"browInnerUp", 1.0f}, {"mouthFrownLeft", 0.8f}, {"mouthFrownRight", 0.8f}}},
      {"relaxed", {{"mouthSmileLeft", 0.4f}, {"mouthSmileRight", 0.4f}, {"eyeSquintLeft", 0.3f}, {"eyeSquintRight", 0.3f}}},
      {"surprised", {{"browInnerUp", 1.0f}, {"browOuterUpLeft", 1.0f}, {"browOuterUpRight", 1.0f},
                     {"eyeWideLeft", 1.0f}, {"eyeWideRight", 1.0f}, {"jawOpen", 0.5f}}},
      {"aa", {{"viseme_aa", 1.0f}}},
      {"ih", {{"viseme_I", 1.0f}}},
      {"ou", {{"viseme_U", 1.0f}}},
      {"ee", {{"viseme_E", 1.0f}}},
      {"oh", {{"viseme_O", 1.0f}}},
      {"blink", {{"eyeBlinkLeft", 1.0f}, {"eyeBlinkRight", 1.0f}}},
      {"blinkLeft", {{"eyeBlinkLeft", 1.0f}}},
      {"blinkRight", {{"eyeBlinkRight", 1.0f}}},
      {"lookUp", {{"eyeLookUpLeft", 1.0f}, {"eyeLookUpRight", 1.0f}}},
      {"lookDown", {{"eyeLookDownLeft", 1.0f}, {"eyeLookDownRight", 1.0f}}},
      {"lookLeft", {{"eyeLookOutLeft", 1.0f}, {"eyeLookInRight", 1.0f}}},
      {"lookRight", {{"eyeLookInLeft", 1.0f}, {"eyeLookOutRight", 1.0f}}},
      {"neutral", {}},
  };
  std::vector<Expression> out;
  for (const auto& [name, binds] : table) {
    Expression e;
    e.name = name;
    e.is_binary = name.rfind("blink", 0) == 0;
    for (const auto& [morph, w] : binds) {
      for (size_t t = 0; t < head.target_names.size(); ++t) {
        if (head.target_names[t] == morph) e.binds.push_back({head_mesh, static_cast<int>(t), w});
      }
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace anima::character::detail
