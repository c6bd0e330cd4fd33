// Key interpolation: Kochanek & Bartels 1984, "Interpolating splines with local tension,
// continuity, and bias control" (SIGGRAPH 18(3) 33-41), in Hermite form; Shoemake 1985,
// "Animating rotation with quaternion curves" (slerp, squad), with the TCB tangents taken in the
// log space of each key.
#include "body/interpolation.h"

#include <algorithm>
#include <cmath>

#include "body/transform.h"

namespace anima::body {

glm::quat slerp(const glm::quat& a, const glm::quat& b_in, float t) {
  glm::quat b = b_in;
  float c = glm::dot(a, b);
  if (c < 0.0f) {
    b = -b;
    c = -c;
  }
  if (c > 0.9995f) return glm::normalize(a + (b - a) * t);
  const float theta = std::acos(glm::clamp(c, -1.0f, 1.0f));
  const float s = std::sin(theta);
  return a * (std::sin((1.0f - t) * theta) / s) + b * (std::sin(t * theta) / s);
}

glm::quat nlerp(const glm::quat& a, const glm::quat& b, float t) {
  const float sign = glm::dot(a, b) < 0.0f ? -1.0f : 1.0f;
  return safeNormalize(a * (1.0f - t) + b * (sign * t));
}

glm::vec3 logUnit(const glm::quat& q) {
  const glm::vec3 v(q.x, q.y, q.z);
  const float s = glm::length(v);
  if (s < 1e-8f) return v;  // sin(theta) ~ theta
  const float theta = std::atan2(s, q.w);
  return v * (theta / s);
}

glm::quat expPure(const glm::vec3& v) {
  const float theta = glm::length(v);
  if (theta < 1e-8f) return glm::normalize(glm::quat(1.0f, v.x, v.y, v.z));
  const float s = std::sin(theta) / theta;
  return glm::quat(std::cos(theta), v.x * s, v.y * s, v.z * s);
}

namespace {

// slerp without choosing the shorter arc (squad needs the raw path between its controls).
glm::quat slerpNoFlip(const glm::quat& a, const glm::quat& b, float t) {
  const float c = glm::clamp(glm::dot(a, b), -1.0f, 1.0f);
  if (std::fabs(c) > 0.9995f) return safeNormalize(a + (b - a) * t);
  const float theta = std::acos(c);
  const float s = std::sin(theta);
  return a * (std::sin((1.0f - t) * theta) / s) + b * (std::sin(t * theta) / s);
}

// Segment index i such that keys[i].time_s <= t < keys[i + 1].time_s (keys.size() >= 2).
template <class K>
std::size_t findSegment(std::span<const K> keys, float time_s) {
  auto it = std::upper_bound(keys.begin(), keys.end(), time_s,
                             [](float t, const K& k) { return t < k.time_s; });
  std::size_t i = static_cast<std::size_t>(it - keys.begin());
  i = i == 0 ? 0 : i - 1;
  return std::min(i, keys.size() - 2);
}

template <class T>
T sampleTcbLinear(std::span<const TcbKey<T>> keys, float time_s) {
  if (keys.empty()) return T{};
  if (keys.size() == 1 || time_s <= keys.front().time_s) return keys.front().value;
  if (time_s >= keys.back().time_s) return keys.back().value;
  const std::size_t i = findSegment(keys, time_s);
  const std::size_t n = keys.size();
  const TcbKey<T>& k0 = keys[i];
  const TcbKey<T>& k1 = keys[i + 1];
  const float dt = k1.time_s - k0.time_s;
  // Neighbours; a missing one is mirrored through the end key with the same spacing.
  const T prev = i > 0 ? keys[i - 1].value : k0.value * 2.0f - k1.value;
  const float dt_prev = i > 0 ? k0.time_s - keys[i - 1].time_s : dt;
  const T next = i + 2 < n ? keys[i + 2].value : k1.value * 2.0f - k0.value;
  const float dt_next = i + 2 < n ? keys[i + 2].time_s - k1.time_s : dt;
  const T m0 = tcbTangents(prev, k0.value, k1.value, k0.tcb, dt_prev, dt).outgoing;
  const T m1 = tcbTangents(k0.value, k1.value, next, k1.tcb, dt, dt_next).incoming;
  return hermite(k0.value, m0, k1.value, m1, (time_s - k0.time_s) / dt);
}

}  // namespace

float sampleTcb(std::span<const TcbKey<float>> keys, float time_s) {
  return sampleTcbLinear(keys, time_s);
}

glm::vec3 sampleTcb(std::span<const TcbKey<glm::vec3>> keys, float time_s) {
  return sampleTcbLinear(keys, time_s);
}

glm::quat squad(const glm::quat& q0, const glm::quat& s0, const glm::quat& s1,
                const glm::quat& q1, float t) {
  return slerpNoFlip(slerpNoFlip(q0, q1, t), slerpNoFlip(s0, s1, t), 2.0f * t * (1.0f - t));
}

SquadControls tcbQuatControls(const glm::quat& prev, const glm::quat& cur, const glm::quat& next,
                              const TcbParams& k, float dt_prev, float dt_next) {
  const glm::quat inv = glm::conjugate(cur);
  // Chords in cur's log space: a ~ cur - prev, b ~ next - cur.
  const glm::vec3 a = -logUnit(alignHemisphere(inv * prev, glm::quat(1, 0, 0, 0)));
  const glm::vec3 b = logUnit(alignHemisphere(inv * next, glm::quat(1, 0, 0, 0)));
  const glm::vec3 zero(0.0f);
  // tcbTangents on the chords: prev = -a, cur = 0, next = b.
  const TcbTangents<glm::vec3> m = tcbTangents(-a, zero, b, k, dt_prev, dt_next);
  return {cur * expPure((a - m.incoming) * 0.5f), cur * expPure((m.outgoing - b) * 0.5f)};
}

glm::quat sampleTcb(std::span<const TcbKey<glm::quat>> keys, float time_s) {
  if (keys.empty()) return glm::quat(1, 0, 0, 0);
  if (keys.size() == 1 || time_s <= keys.front().time_s) return safeNormalize(keys.front().value);
  if (time_s >= keys.back().time_s) return safeNormalize(keys.back().value);
  const std::size_t i = findSegment(keys, time_s);
  const std::size_t n = keys.size();
  const float dt = keys[i + 1].time_s - keys[i].time_s;
  // A hemisphere-consistent window of up to four keys.
  const glm::quat q0 = safeNormalize(keys[i].value);
  const glm::quat q1 = alignHemisphere(safeNormalize(keys[i + 1].value), q0);
  // Mirrored phantoms at the ends: cur * (next^-1 cur) continues the chord.
  const glm::quat qp = i > 0 ? alignHemisphere(safeNormalize(keys[i - 1].value), q0)
                             : q0 * glm::conjugate(q1) * q0;
  const glm::quat qn = i + 2 < n ? alignHemisphere(safeNormalize(keys[i + 2].value), q1)
                                 : q1 * glm::conjugate(q0) * q1;
  const float dt_prev = i > 0 ? keys[i].time_s - keys[i - 1].time_s : dt;
  const float dt_next = i + 2 < n ? keys[i + 2].time_s - keys[i + 1].time_s : dt;
  const SquadControls c0 = tcbQuatControls(qp, q0, q1, keys[i].tcb, dt_prev, dt);
  const SquadControls c1 = tcbQuatControls(q0, q1, qn, keys[i + 1].tcb, dt, dt_next);
  return safeNormalize(squad(q0, c0.s_out, c1.s_in, q1, (time_s - keys[i].time_s) / dt));
}

}  // namespace anima::body
