#pragma once
// A planned behaviour compiled once into a typed program: its part of the body, its phase times
// as numbers on the realizer clock, typed parameters and resolved targets. Frames read programs,
// never the IR (STYLE.md, Hot paths).

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "realizer/behaviors/gesture_lexicon.h"

namespace anima::realizer {

enum class ProgramKind : uint8_t {
  Gesture, Pointing, Head, HeadDirectionShift, Gaze, GazeShift, Posture, PostureShift, Locomotion,
  Face, FaceShift, Speech,
};

inline constexpr double kNever = std::numeric_limits<double>::infinity();

// Sync-point times, seconds on the realizer clock. Types without a point get it interpolated
// (gaze: strokeStart = stroke = strokeEnd = ready).
struct PhaseTimes {
  double start_s = 0, ready_s = 0, stroke_start_s = 0, stroke_s = 0, stroke_end_s = 0, relax_s = 0, end_s = 0;
};

enum class GazeInfluence : uint8_t { Auto, Eyes, Neck, Shoulder, Waist, Whole };
enum class HeadMotion : uint8_t { Nod, Shake, Tilt, TiltLeft, TiltRight, TurnLeft, TurnRight, TurnUp, TurnDown, Toss, Wiggle, Waggle, Orient };
enum class Stance : uint8_t { Standing, Sitting, Crouching, Kneeling, Lying };

struct Program {
  ProgramKind kind = ProgramKind::Gesture;
  PhaseTimes t;
  double cut_s = kNever;      // interrupted (REPLACE, interrupt) at this time: retract from there
  int order = 0;              // plan order, the tie-breaker between equal starts
  std::string id;             // "bml1:g1", for diagnostics
  int character = 0;          // index into the run's characters

  // Gesture / pointing / posture arms: which arms (+1 right, -1 left, 0 both).
  int side = 1;
  const GestureForm* gesture = nullptr;
  // Coarticulation, per arm (0 right, 1 left): the next gesture on that arm starts soon after this
  // one's relax, so this one holds its last pose until then instead of retracting.
  bool hold_to_next[2] = {false, false};
  double hold_until_s[2] = {0, 0};

  // Head
  HeadMotion head = HeadMotion::Nod;
  float amount = 0.5f;        // 0..1
  std::vector<double> strokes_s;  // stroke, stroke:1, ... (realizer clock)
  float last_cycle01 = 1.0f;      // a fractional repetition: how much of the last cycle is done

  // Gaze / pointing / locomotion / headDirectionShift: target in the character frame (metres)
  glm::vec3 target{0.0f, 1.6f, 2.0f};
  int target_character = -1;  // the target is another character's head
  GazeInfluence influence = GazeInfluence::Auto;
  float offset_yaw_rad = 0, offset_pitch_rad = 0;  // offsetAngle/offsetDirection (+yaw = to the character's left, +pitch = up)
  float head_yaw_rad = 0, head_pitch_rad = 0, head_roll_rad = 0;  // headDirectionShift by angles (FML hdmv)
  bool by_angles = false;

  // Locomotion: where the walk starts and the heading it starts with (filled in time order)
  glm::vec3 walk_from{0.0f};
  float walk_heading_from_rad = 0;
  float walk_heading_rad = 0;

  // Posture
  Stance stance = Stance::Standing;
  const PostureArms* posture_arms[2] = {nullptr, nullptr};  // pose part per arm (0 right, 1 left); null: neutral
  float lean_rad = 0;     // LEANING_FORWARD (+) / LEANING_BACKWARD (-)
  bool legs_open = false;

  // Face and speech: index into the realizer's face program and viseme tables
  int face = -1;
};

}  // namespace anima::realizer
