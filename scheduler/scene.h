#pragma once
// Named targets for gaze, pointing, locomotion and headDirectionShift (DESIGN.md, Targets):
// metres in the character's space, +Z forward, Y up.

#include <array>
#include <map>
#include <string>

namespace anima::scheduler {

struct Scene {
  std::map<std::string, std::array<double, 3>, std::less<>> targets;
  bool has(std::string_view name) const { return targets.find(name) != targets.end(); }
};

// camera and user in front at eye height, left, right, up, down, and the peer suite's
// bluebox and redbox.
Scene defaultScene();

}  // namespace anima::scheduler
