#pragma once
// Several characters in one file: copies of one Character, each under a root node of its own
// named after the character id, placed in the scene (translation and a turn about +Y). Joint,
// mesh and skin indices of copy k are those of the original plus copy k's offsets; materials are
// shared. The humanoid mapping and expressions are the first copy's.

#include <span>
#include <string>
#include <vector>

#include "character/character.h"

namespace anima::character {

struct Placement {
  std::string id;                   // the root node's name
  glm::vec3 position_m{0.0f};       // model space
  float yaw_rad = 0.0f;             // about +Y
};

struct CombinedCharacter {
  Character character;
  std::vector<int> root;            // per copy: its root node (joint index)
  std::vector<int> joint_offset;    // per copy: add to an original joint index
  std::vector<int> mesh_offset;     // per copy: add to an original mesh index
};

CombinedCharacter combineCopies(const Character& one, std::span<const Placement> placements);

}  // namespace anima::character
