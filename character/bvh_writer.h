#pragma once
// BVH export of a character's skeleton motion (Biovision hierarchy, as in the CMU mocap
// library): HIERARCHY with OFFSETs from the rest pose's local translations, MOTION with one line
// per frame. The root has 6 channels `Xposition Yposition Zposition Zrotation Yrotation
// Xrotation`, every other joint 3 channels `Zrotation Yrotation Xrotation` (R = Rz * Ry * Rx),
// angles in degrees, lengths in metres (the character's units). A joint's BVH rotation is its
// full local rotation (rest rotation included), so local = T(offset) * R exactly.

#include <string>

#include "character/animation.h"
#include "character/character.h"
#include "character/error.h"

namespace anima::character {

// The hierarchy is the tree holding the hips (or the first root when the humanoid is unknown),
// without mesh nodes. Joints the animation does not drive keep their rest rotation.
Result<std::string> writeBvh(const Character& character, const Animation& animation);

Status writeBvhFile(const Character& character, const Animation& animation, const std::string& path);

}  // namespace anima::character
