#pragma once
// A scene file (`--scene F.json`): {"targets":{"name":[x,y,z],...}} in metres, added to the
// default scene (the same names override).

#include <optional>
#include <string>
#include <string_view>

#include "scheduler/scene.h"

namespace anima::realizer {

// nullopt with *error set ("a scene is ..." / "target 'x' must be ...", code SCENE_INVALID).
std::optional<scheduler::Scene> readScene(std::string_view json, std::string* error);

}  // namespace anima::realizer
