#include "realizer/scene_file.h"

#include <nlohmann/json.hpp>

namespace anima::realizer {

std::optional<scheduler::Scene> readScene(std::string_view json, std::string* error) {
  scheduler::Scene scene = scheduler::defaultScene();
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("targets") || !j["targets"].is_object()) {
    if (error) *error = "a scene is {\"targets\":{\"name\":[x,y,z],...}}";
    return std::nullopt;
  }
  for (const auto& [name, v] : j["targets"].items()) {
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
      if (error) *error = "target '" + name + "' must be [x,y,z] in metres";
      return std::nullopt;
    }
    scene.targets[name] = {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
  }
  return scene;
}

}  // namespace anima::realizer
