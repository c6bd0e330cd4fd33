#pragma once
// What a character offers (`anima character`): humanoid bones found (VRM name -> node name), its
// morph targets, and the channels it lacks (VRM bones, ARKit shapes, visemes, VRM expressions).

#include <string>
#include <utility>
#include <vector>

#include "character/character.h"
#include "character/face_binding.h"

namespace anima::character {

struct CharacterReport {
  std::string humanoid_source;                              // "VRMC_vrm", "VRM0", "names", "mapping", "none"
  std::vector<std::pair<std::string, std::string>> bones;   // VRM order: (VRM name, node name)
  std::vector<std::string> morphs;                          // unique target names, first-seen order
  std::vector<std::string> missing;                         // bones, then ARKit, visemes, expressions
  std::vector<std::pair<std::string, std::string>> bound;   // face channel -> "morph"/"expression"/"bone"
  size_t joints = 0, meshes = 0, skins = 0, vertices = 0;
};

CharacterReport makeReport(const Character& character);

// {"bones":{VRM_NAME:NODE_NAME,...},"morphs":[...],"missing":[...]} (DESIGN.md, Characters),
// keys in the report's order, one line, no trailing newline.
std::string reportJson(const CharacterReport& report);

// Human-readable, several lines, ends with a newline.
std::string reportText(const CharacterReport& report);

}  // namespace anima::character
