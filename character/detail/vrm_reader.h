#pragma once
// Private: reads the VRM humanoid and expressions from a tinygltf model into a Character whose
// joints and meshes are already built. VRM 1.0: extensions.VRMC_vrm (humanoid.humanBones,
// expressions.preset/custom). VRM 0.x: extensions.VRM (humanoid.humanBones,
// blendShapeMaster.blendShapeGroups), renamed to 1.0 bones and presets (VRM migration notes).
// Bad references inside the extension are skipped, not fatal: the rest of the file is usable.

#include "character/character.h"
#include "character/detail/tinygltf.h"

namespace anima::character::detail {

// Returns true when a VRM extension was found (humanoid_source is set to Vrm1 or Vrm0).
bool readVrm(const tinygltf::Model& model, Character& character);

}  // namespace anima::character::detail
