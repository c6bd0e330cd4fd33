#pragma once
// What the parts of BodyFrame (body_frame.cpp, body_arms.cpp, body_gaze.cpp, body_stance.cpp)
// share: easing, angles in the character frame, the idle layer's generator, and the tables of
// gaze shares and joint limits.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "character/humanoid.h"

namespace anima::realizer::body_detail {

using character::HumanBone;
using B = HumanBone;
inline constexpr float kPi = 3.14159265358979f;
inline constexpr float kDeg = kPi / 180.0f;
inline constexpr double kRetract_s = 0.45;     // retraction after an interruption
inline constexpr double kCoarticulate_s = 0.5; // Greta's time-distance threshold
inline constexpr double kHeadLatency_s = 0.05;

inline int idx(B b) { return static_cast<int>(b); }

inline float ease(double u) {
  if (!(u > 0.0)) return 0.0f;
  if (u >= 1.0) return 1.0f;
  const auto f = static_cast<float>(u);
  return f * f * (3.0f - 2.0f * f);
}

inline double phase01(double t, double a, double b) { return b - a > 1e-6 ? (t - a) / (b - a) : (t >= b ? 1.0 : 0.0); }

inline glm::quat yawPitchRoll(float yaw, float pitch, float roll) {
  return glm::angleAxis(yaw, glm::vec3(0, 1, 0)) * glm::angleAxis(pitch, glm::vec3(1, 0, 0)) *
         glm::angleAxis(roll, glm::vec3(0, 0, 1));
}

inline glm::vec2 yawPitchOf(const glm::vec3& d) {
  const float h = std::sqrt(d.x * d.x + d.z * d.z);
  return {std::atan2(d.x, d.z), std::atan2(-d.y, h)};
}

inline float wrapPi(float a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

// Small deterministic generator (splitmix64): the same seed gives the same idle motion anywhere.
inline uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
inline double uniform01(uint64_t seed, uint64_t k) { return static_cast<double>(mix(seed * 0x100000001B3ull + k) >> 11) * 0x1.0p-53; }

inline constexpr B kChain[6] = {B::hips, B::spine, B::chest, B::upperChest, B::neck, B::head};
// Gaze shares over the chain per influence, yaw (pitch uses the same), and per-joint limits.
inline constexpr float kShares[6][6] = {
    {0, 0, 0, 0, 0.45f, 0.55f},          // Auto (resolved before use)
    {0, 0, 0, 0, 0, 0},                  // Eyes
    {0, 0, 0, 0, 0.45f, 0.55f},          // Neck
    {0, 0, 0.1f, 0.15f, 0.35f, 0.4f},    // Shoulder
    {0, 0.15f, 0.15f, 0.15f, 0.25f, 0.3f},  // Waist
    {0.3f, 0.1f, 0.1f, 0.1f, 0.2f, 0.2f},   // Whole
};
inline constexpr float kYawLimit[6] = {180 * kDeg, 20 * kDeg, 20 * kDeg, 15 * kDeg, 45 * kDeg, 40 * kDeg};
inline constexpr float kPitchLimit[6] = {10 * kDeg, 10 * kDeg, 8 * kDeg, 6 * kDeg, 30 * kDeg, 35 * kDeg};
inline constexpr float kEyeYaw = 40 * kDeg, kEyePitch = 30 * kDeg;
inline constexpr float kEyeFirst = 15 * kDeg;  // the eyes take the first 15 degrees (AsapRealizer)

// Joint limits in normalized space: the largest rotation from the T-pose per bone (degrees).
struct Limit {
  B bone;
  float max_deg;
};
inline constexpr Limit kLimits[] = {
    {B::spine, 35}, {B::chest, 30}, {B::upperChest, 25}, {B::neck, 50}, {B::head, 50},
    {B::leftLowerArm, 150}, {B::rightLowerArm, 150}, {B::leftLowerLeg, 150}, {B::rightLowerLeg, 150},
    {B::leftHand, 110}, {B::rightHand, 110},
};

}  // namespace anima::realizer::body_detail
