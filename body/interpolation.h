// Interpolation of scalar, position (vec3) and rotation (quat) channels.
//
// Curves on the unit interval t in [0, 1] between keys; tangents are "per unit parameter" of
// the segment they belong to (multiply by 1 / segment duration for a time derivative).
// Kochanek-Bartels (TCB) splines with per-key tension / continuity / bias, including the
// correction for unequal key spacing, for float and vec3 (Hermite form) and for unit
// quaternions (squad form, tangents in the log space of each key).
#pragma once

#include <span>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace anima::body {

// ---- Polynomial curves, T = float or glm::vec3 ----

template <class T>
T lerp(const T& a, const T& b, float t) {
  return a + (b - a) * t;
}

// de Casteljau: lerp of lerps. Passes through p0 (t = 0) and p2 (t = 1).
template <class T>
T bezierQuadratic(const T& p0, const T& p1, const T& p2, float t) {
  return lerp(lerp(p0, p1, t), lerp(p1, p2, t), t);
}

// Cubic Bezier; end tangents are 3 (p1 - p0) and 3 (p3 - p2).
template <class T>
T bezierCubic(const T& p0, const T& p1, const T& p2, const T& p3, float t) {
  const float u = 1.0f - t;
  return p0 * (u * u * u) + p1 * (3.0f * u * u * t) + p2 * (3.0f * u * t * t) + p3 * (t * t * t);
}

// Cubic Hermite with the basis functions h00, h10, h01, h11: value p0 / p1 and tangent m0 / m1
// at t = 0 / 1.
template <class T>
T hermite(const T& p0, const T& m0, const T& p1, const T& m1, float t) {
  const float t2 = t * t, t3 = t2 * t;
  return p0 * (2.0f * t3 - 3.0f * t2 + 1.0f) + m0 * (t3 - 2.0f * t2 + t) +
         p1 * (-2.0f * t3 + 3.0f * t2) + m1 * (t3 - t2);
}

// d/dt of hermite().
template <class T>
T hermiteDerivative(const T& p0, const T& m0, const T& p1, const T& m1, float t) {
  const float t2 = t * t;
  return p0 * (6.0f * t2 - 6.0f * t) + m0 * (3.0f * t2 - 4.0f * t + 1.0f) +
         p1 * (-6.0f * t2 + 6.0f * t) + m1 * (3.0f * t2 - 2.0f * t);
}

// Uniform Catmull-Rom between p1 and p2 (tangents (p2 - p0) / 2 and (p3 - p1) / 2); C1.
template <class T>
T catmullRom(const T& p0, const T& p1, const T& p2, const T& p3, float t) {
  return hermite(p1, (p2 - p0) * 0.5f, p2, (p3 - p1) * 0.5f, t);
}

// ---- Kochanek-Bartels ----

// Per-key shape parameters, each in [-1, 1]. tension +1 shortens the tangents (tighter, zero
// tangent at +1), -1 lengthens them (rounder). continuity != 0 makes the incoming and outgoing
// tangents differ (a corner). bias +1 turns both tangents towards the previous segment's
// direction, so the curve carries on past the key and overshoots after it ("Nachlauf",
// follow-through); bias -1 turns them towards the next segment, so the overshoot comes before
// the key ("Vorlauf", anticipation).
struct TcbParams {
  float tension = 0.0f;
  float continuity = 0.0f;
  float bias = 0.0f;
};

template <class T>
struct TcbTangents {
  T incoming;  // at the key, per unit parameter of the segment that ends at the key
  T outgoing;  // at the key, per unit parameter of the segment that starts at the key
};

// Tangents at `cur` from its neighbours. dt_prev / dt_next (> 0, seconds) are the durations of
// the segments before and after the key; unequal durations scale the incoming tangent by
// 2 dt_prev / (dt_prev + dt_next) and the outgoing by 2 dt_next / (dt_prev + dt_next)
// (Kochanek & Bartels 1984, section 4), which keeps the time derivative continuous when
// continuity = 0.
template <class T>
TcbTangents<T> tcbTangents(const T& prev, const T& cur, const T& next, const TcbParams& k,
                           float dt_prev = 1.0f, float dt_next = 1.0f) {
  const T d0 = cur - prev;
  const T d1 = next - cur;
  const float t1 = 1.0f - k.tension;
  const float in_a = 0.5f * t1 * (1.0f - k.continuity) * (1.0f + k.bias);
  const float in_b = 0.5f * t1 * (1.0f + k.continuity) * (1.0f - k.bias);
  const float out_a = 0.5f * t1 * (1.0f + k.continuity) * (1.0f + k.bias);
  const float out_b = 0.5f * t1 * (1.0f - k.continuity) * (1.0f - k.bias);
  const float sum = dt_prev + dt_next;
  const float in_scale = sum > 0.0f ? 2.0f * dt_prev / sum : 1.0f;
  const float out_scale = sum > 0.0f ? 2.0f * dt_next / sum : 1.0f;
  return {(d0 * in_a + d1 * in_b) * in_scale, (d0 * out_a + d1 * out_b) * out_scale};
}

template <class T>
struct TcbKey {
  float time_s = 0.0f;  // strictly increasing along a curve
  T value{};
  TcbParams tcb{};
};

// Samples a TCB spline through keys (sorted by strictly increasing time) at time_s. Before the
// first / after the last key the end value is held. End keys use a phantom neighbour mirrored
// through the end key (so T = C = B = 0 gives the chord direction there). An empty span gives T{}.
float sampleTcb(std::span<const TcbKey<float>> keys, float time_s);
glm::vec3 sampleTcb(std::span<const TcbKey<glm::vec3>> keys, float time_s);
// Rotations: keys are made hemisphere-consistent on the fly; the result is a unit quaternion.
glm::quat sampleTcb(std::span<const TcbKey<glm::quat>> keys, float time_s);

// ---- Rotations ----

// Spherical linear interpolation along the shorter arc; constant angular velocity.
glm::quat slerp(const glm::quat& a, const glm::quat& b, float t);
// Normalised lerp along the shorter arc: cheaper, same path, non-constant velocity.
glm::quat nlerp(const glm::quat& a, const glm::quat& b, float t);

// Quaternion log / exp for unit quaternions: logUnit(q) = axis * half_angle (radians).
glm::vec3 logUnit(const glm::quat& q);
glm::quat expPure(const glm::vec3& v);

// Shoemake's squad: slerp(slerp(q0, q1, t), slerp(s0, s1, t), 2t(1-t)), with s0 / s1 the inner
// control quaternions of q0 / q1 (see tcbQuatControls). No hemisphere flipping inside.
glm::quat squad(const glm::quat& q0, const glm::quat& s0, const glm::quat& s1,
                const glm::quat& q1, float t);

// Inner squad controls at key `cur` for TCB tangents computed in cur's log space.
// s_in is used by the segment ending at cur, s_out by the segment starting at cur.
struct SquadControls {
  glm::quat s_in;
  glm::quat s_out;
};
SquadControls tcbQuatControls(const glm::quat& prev, const glm::quat& cur, const glm::quat& next,
                              const TcbParams& k, float dt_prev = 1.0f, float dt_next = 1.0f);

}  // namespace anima::body
