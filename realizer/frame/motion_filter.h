#pragma once
// The last stage of every body frame: each bone follows its target rotation with bounded angular
// speed and bounded angular acceleration, so whatever the behaviours ask (a cut, a take-over, an
// interruption) the character never pops and its motion stays C1 (slow-in/slow-out). A target
// that moves within the bounds is followed exactly, without lag.
//
// The controller is a discrete time-optimal tracker (bang-bang with a braking curve, as in
// Kröger & Wahl 2010's online trajectory generation, reduced to one step per frame): the wanted
// per-frame rotation is the remaining error, capped by the speed bound and by the speed from which
// the acceleration bound can still stop at the target; the change of speed is then capped by the
// acceleration bound. Rotations are per-frame rotation vectors in the parent's frame, the same
// measure the motion rules use.

#include <array>
#include <span>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace anima::realizer {

struct MotionBounds {
  float max_step_rad = 0.0f;   // largest rotation per frame
  float max_accel_rad = 0.0f;  // largest change of the per-frame rotation vector per frame; 0 = unbounded
};

// Rotation vector (axis * angle, radians) of a unit quaternion, shortest arc.
glm::vec3 rotationVector(const glm::quat& q);
glm::quat fromRotationVector(const glm::vec3& v);

// One tracked rotation: state is the current rotation and the last per-frame rotation vector.
struct TrackedRotation {
  glm::quat current{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 velocity{0.0f};  // rotation vector of the last frame's step (parent frame)
  bool started = false;      // the first step jumps to the target (frame 0)
};

// Moves `state` one frame towards `target` within `bounds`; returns the new rotation.
glm::quat trackStep(TrackedRotation& state, const glm::quat& target, const MotionBounds& bounds);

// The same for a vector quantity (a translation in metres), with per-frame step and accel bounds.
struct TrackedVector {
  glm::vec3 current{0.0f};
  glm::vec3 velocity{0.0f};
  bool started = false;
};
glm::vec3 trackStep(TrackedVector& state, const glm::vec3& target, float max_step, float max_accel);

}  // namespace anima::realizer
