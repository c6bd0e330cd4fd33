// Gaze (look-at) over a chain of joints with per-joint weights: spine, chest, neck, head, then
// the eyes, each taking a share of the turn that is still missing.
#pragma once

#include <cstdint>
#include <span>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "body/transform.h"

namespace anima::body {

struct GazeJoint {
  int joint = -1;             // skeleton joint index
  float weight01 = 1.0f;      // share of the remaining turn this joint takes
  float max_angle_rad = 3.14159265f;  // largest correction at this joint
};

// The chain runs from the lowest joint to the highest (e.g. spine, chest, neck, head), each a
// descendant of the previous. The aim origin and axis belong to the last chain joint (a point
// between the eyes, the face's forward axis). Each joint turns about its pivot by weight01 of the
// rotation that would still aim the origin's axis at the target (solved exactly for the offset
// origin; the share is a normalised lerp from the identity, exact at 0, 0.5 and 1, as in ozz's
// IKAimJob); the last joint should have weight 1 for the head to face the target. Then each eye (optional, descendants of the last chain joint) is
// turned fully (its own weight01 and max_angle_rad apply) so that its eye_forward_local axis
// points at the target.
// Reads model-space transforms of the current pose (LocalToModelJob) and writes the chain's and
// the eyes' local rotations into `local`; other joints are untouched. Model transforms are not
// updated (run LocalToModelJob again).
struct GazeJob {
  std::span<const std::int16_t> parents;    // Skeleton::parents
  std::span<const glm::mat4> model;         // one per joint, model space, current pose
  std::span<const GazeJoint> chain;         // lowest first; 1 to 16 joints
  std::span<const GazeJoint> eyes;          // 0 to 2 joints
  glm::vec3 origin_local{0.0f};             // aim origin in the last chain joint's frame, metres
  glm::vec3 forward_local{0.0f, 0.0f, 1.0f};      // aim axis in the last chain joint's frame
  glm::vec3 eye_forward_local{0.0f, 0.0f, 1.0f};  // aim axis in each eye's frame
  glm::vec3 target{0.0f};                   // model space
  float weight01 = 1.0f;                    // blends the whole gaze in and out
  std::span<Transform> local;               // in/out, one per joint

  bool validate() const;
  bool run() const;
};

inline constexpr int kMaxGazeJoints = 16;

}  // namespace anima::body
