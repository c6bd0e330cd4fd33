#pragma once
// Mapping a character's nodes to VRM 1.0 humanoid bones when the file has no VRM data: by name
// (Mixamo `mixamorig:`, Blender `.L/.R`, `_L/_R`, `Left/Right`, `L_/R_` and `l_/r_` spellings, and
// a RobotExpressive profile per shared/reference/vocabularies.md §1), or from a mapping file.

#include <optional>
#include <string>
#include <string_view>

#include "character/character.h"
#include "character/error.h"

namespace anima::character {

// The bone a node name stands for under the generic rules (no rig profile), e.g.
// "mixamorig:LeftForeArm" -> leftLowerArm, "UpperArm.L" -> leftUpperArm, "thigh_R" -> rightUpperLeg.
std::optional<HumanBone> humanBoneForNodeName(std::string_view node_name);

// Resets character.humanoid and fills it from joint names. Skin joints win over other nodes of
// the same name (exporters often name a mesh node after its bone). Rigs matching a known
// profile (RobotExpressive) use that profile's table. Sets humanoid_source to ByName when any
// bone is found.
void mapHumanoidByName(Character& character);

// Applies a mapping file's text, {"VRM_NAME":"node name",...}, on top of the current mapping.
// Fails with BadMapping (nothing changed) on bad JSON, a non-string value, an unknown VRM name
// or a node name the character does not have.
Status applyHumanoidMapping(Character& character, std::string_view json_text);

// Reads the file at `path` and applies it (FileNotReadable / BadMapping).
Status loadHumanoidMapping(Character& character, const std::string& path);

}  // namespace anima::character
