#include "scheduler/scene.h"

namespace anima::scheduler {

Scene defaultScene() {
  Scene s;
  s.targets = {
      {"camera", {0.0, 1.6, 2.0}}, {"user", {0.0, 1.6, 1.5}},  {"left", {1.5, 1.5, 1.5}},
      {"right", {-1.5, 1.5, 1.5}}, {"up", {0.0, 3.0, 1.5}},     {"down", {0.0, 0.5, 1.0}},
      {"bluebox", {0.8, 1.0, 1.2}}, {"redbox", {-0.8, 1.0, 1.2}},
  };
  return s;
}

}  // namespace anima::scheduler
