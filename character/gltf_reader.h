#pragma once
// Loading glTF 2.0 (.gltf / .glb) and VRM 0.x / 1.0 files into a Character.
// Hostile or malformed input gives a CharacterError, never a crash or an exception.

#include <cstdint>
#include <span>
#include <string>

#include "character/character.h"
#include "character/error.h"

namespace anima::character {

// Loads the file at `path`. Humanoid bones come from VRMC_vrm (1.0) or extensions.VRM (0.x)
// when present, else from node names (mapHumanoidByName). External buffers of a .gltf are read
// relative to the file's folder.
Result<Character> loadCharacter(const std::string& path);

// Same from memory; `base_dir` is where a .gltf's external buffers live ("" = none allowed).
Result<Character> loadCharacterFromMemory(std::span<const uint8_t> bytes, const std::string& base_dir = "");

}  // namespace anima::character
