#pragma once
// Writing a Character (and optionally one Animation) as binary glTF 2.0 (GLB). Morph target names
// go in mesh.extras.targetNames; a character whose humanoid came from VRM 1.0 data (the default
// character) also gets a VRMC_vrm extension with its humanoid bones and expressions.
// Output is deterministic: the same input gives the same bytes.

#include <cstdint>
#include <string>
#include <vector>

#include "character/animation.h"
#include "character/character.h"
#include "character/error.h"

namespace anima::character {

// GLB bytes of `character`, with `animation` (nullptr = none) as the file's one animation.
// Fails with BadAnimation (see validateAnimation) or WriteFailed.
Result<std::vector<uint8_t>> writeGlb(const Character& character, const Animation* animation = nullptr);

// Same, to a file.
Status writeGlbFile(const Character& character, const Animation* animation, const std::string& path);

}  // namespace anima::character
