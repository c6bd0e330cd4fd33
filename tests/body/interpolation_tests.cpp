#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include <vector>

#include "body/interpolation.h"
#include "body/transform.h"
#include "test_util.h"

using namespace anima::body;
using anima::body::test::deg;
using anima::body::test::rotationDistance;

namespace {

// Numerical time derivative of a TCB curve just left / right of time t.
template <class T>
T slopeLeft(std::span<const TcbKey<T>> keys, float t, float h = 1e-3f) {
  return (sampleTcb(keys, t) - sampleTcb(keys, t - h)) / h;
}
template <class T>
T slopeRight(std::span<const TcbKey<T>> keys, float t, float h = 1e-3f) {
  return (sampleTcb(keys, t + h) - sampleTcb(keys, t)) / h;
}

}  // namespace

TEST_SUITE("body") {

TEST_CASE("curvesHitTheirEndpoints") {
  const glm::vec3 a(0, 0, 0), b(1, 2, 0), c(3, -1, 1), d(4, 0, 2);
  CHECK(lerp(a, d, 0.0f) == a);
  CHECK(lerp(a, d, 1.0f) == d);
  CHECK(glm::length(bezierQuadratic(a, b, c, 0.0f) - a) < 1e-6f);
  CHECK(glm::length(bezierQuadratic(a, b, c, 1.0f) - c) < 1e-6f);
  CHECK(glm::length(bezierCubic(a, b, c, d, 0.0f) - a) < 1e-6f);
  CHECK(glm::length(bezierCubic(a, b, c, d, 1.0f) - d) < 1e-6f);
  CHECK(glm::length(hermite(a, b, d, c, 0.0f) - a) < 1e-6f);
  CHECK(glm::length(hermite(a, b, d, c, 1.0f) - d) < 1e-6f);
  CHECK(glm::length(catmullRom(a, b, c, d, 0.0f) - b) < 1e-6f);
  CHECK(glm::length(catmullRom(a, b, c, d, 1.0f) - c) < 1e-6f);
  CHECK(lerp(2.0f, 4.0f, 0.25f) == doctest::Approx(2.5f));
}

TEST_CASE("hermiteHasTheGivenEndTangents") {
  const glm::vec3 p0(0, 0, 0), m0(1, 2, 3), p1(1, 1, 1), m1(-2, 0, 1);
  CHECK(glm::length(hermiteDerivative(p0, m0, p1, m1, 0.0f) - m0) < 1e-5f);
  CHECK(glm::length(hermiteDerivative(p0, m0, p1, m1, 1.0f) - m1) < 1e-5f);
  // Cubic Bezier end tangent is 3 (p1 - p0).
  const float h = 1e-3f;
  const glm::vec3 b1(1, 0, 0), b2(2, 1, 0), b3(3, 1, 0);
  const glm::vec3 slope = (bezierCubic(p0, b1, b2, b3, h) - p0) / h;
  CHECK(glm::length(slope - 3.0f * (b1 - p0)) < 1e-2f);
}

TEST_CASE("catmullRomIsC1AcrossSegments") {
  const float p[5] = {0.0f, 1.0f, 3.0f, 2.0f, 5.0f};
  const float h = 1e-3f;
  const float left = (catmullRom(p[0], p[1], p[2], p[3], 1.0f) - catmullRom(p[0], p[1], p[2], p[3], 1.0f - h)) / h;
  const float right = (catmullRom(p[1], p[2], p[3], p[4], h) - catmullRom(p[1], p[2], p[3], p[4], 0.0f)) / h;
  CHECK(left == doctest::Approx(right).epsilon(0.01));
}

TEST_CASE("tcbWithZeroParametersIsCatmullRom") {
  const std::vector<TcbKey<float>> keys = {{0, 0.0f, {}}, {1, 1.0f, {}}, {2, 3.0f, {}}, {3, 2.0f, {}}};
  for (float t : {1.1f, 1.5f, 1.9f}) {
    CHECK(sampleTcb(std::span(keys), t) == doctest::Approx(catmullRom(0.0f, 1.0f, 3.0f, 2.0f, t - 1.0f)).epsilon(1e-4));
  }
}

TEST_CASE("tcbPassesThroughEveryKeyAndHoldsOutside") {
  const std::vector<TcbKey<glm::vec3>> keys = {
      {0.0f, {0, 0, 0}, {0.5f, 0.2f, -0.3f}}, {0.4f, {1, 2, 0}, {-0.5f, 0.7f, 0.4f}},
      {1.5f, {3, 1, 1}, {1.0f, -1.0f, 1.0f}}, {2.0f, {2, 0, 3}, {}}};
  for (const auto& k : keys) CHECK(glm::length(sampleTcb(std::span(keys), k.time_s) - k.value) < 1e-5f);
  CHECK(sampleTcb(std::span(keys), -1.0f) == keys.front().value);
  CHECK(sampleTcb(std::span(keys), 9.0f) == keys.back().value);
}

TEST_CASE("tcbTimeDerivativeIsContinuousWithUnequalKeySpacing") {
  // Keys 0.2 s and 1.0 s apart around the middle key: the spacing correction keeps the velocity.
  const std::vector<TcbKey<float>> keys = {{0.0f, 0.0f, {}}, {0.2f, 1.0f, {0.3f, 0.0f, 0.4f}},
                                           {1.2f, -2.0f, {}}, {1.5f, 0.5f, {}}};
  const float l = slopeLeft(std::span(keys), 0.2f, 1e-4f);
  const float r = slopeRight(std::span(keys), 0.2f, 1e-4f);
  CHECK(l == doctest::Approx(r).epsilon(0.01));
  // Without the correction (uniform-parameter tangents), velocities differ by the spacing ratio.
  const TcbTangents<float> raw = tcbTangents(0.0f, 1.0f, -2.0f, keys[1].tcb);
  CHECK(std::fabs(raw.incoming / 0.2f - raw.outgoing / 1.0f) > 0.3f);
}

TEST_CASE("tcbTensionOneShortensTangentsToZero") {
  const TcbTangents<glm::vec3> loose = tcbTangents(glm::vec3(0), glm::vec3(1, 1, 0), glm::vec3(2, 0, 0), {});
  const TcbTangents<glm::vec3> tight = tcbTangents(glm::vec3(0), glm::vec3(1, 1, 0), glm::vec3(2, 0, 0), {1.0f, 0.0f, 0.0f});
  const TcbTangents<glm::vec3> half = tcbTangents(glm::vec3(0), glm::vec3(1, 1, 0), glm::vec3(2, 0, 0), {0.5f, 0.0f, 0.0f});
  CHECK(glm::length(tight.outgoing) < 1e-6f);
  CHECK(glm::length(half.outgoing) == doctest::Approx(0.5f * glm::length(loose.outgoing)));
  // Tighter: on a square path the segment between two keys bulges away from its chord less as
  // tension grows; at tension 1 (zero tangents) it is the chord itself.
  std::vector<TcbKey<glm::vec3>> keys = {{0, {0, 0, 0}, {}}, {1, {1, 0, 0}, {}}, {2, {1, 1, 0}, {}},
                                         {3, {0, 1, 0}, {}}};
  auto bulge = [&](float tension) {
    for (auto& k : keys) k.tcb.tension = tension;
    float m = 0.0f;
    for (float t = 1.0f; t <= 2.0f; t += 0.01f) {
      m = std::max(m, std::fabs(sampleTcb(std::span<const TcbKey<glm::vec3>>(keys), t).x - 1.0f));
    }
    return m;
  };
  const float round = bulge(-1.0f), normal = bulge(0.0f), chord = bulge(1.0f);
  CHECK(chord < 1e-5f);
  CHECK(normal > 0.05f);
  CHECK(round > normal);
}

TEST_CASE("tcbNonZeroContinuityMakesACorner") {
  std::vector<TcbKey<glm::vec3>> keys = {{0, {0, 0, 0}, {}}, {1, {1, 1, 0}, {}}, {2, {2, 0, 0}, {}}, {3, {3, 1, 0}, {}}};
  auto kink = [&]() {
    const glm::vec3 l = glm::normalize(slopeLeft(std::span<const TcbKey<glm::vec3>>(keys), 1.0f, 1e-4f));
    const glm::vec3 r = glm::normalize(slopeRight(std::span<const TcbKey<glm::vec3>>(keys), 1.0f, 1e-4f));
    return std::acos(glm::clamp(glm::dot(l, r), -1.0f, 1.0f));
  };
  CHECK(kink() < deg(1));  // C = 0: smooth
  keys[1].tcb.continuity = -1.0f;
  CHECK(kink() > deg(45));  // C = -1: incoming along p1-p0, outgoing along p2-p1: a sharp corner
  keys[1].tcb.continuity = 1.0f;
  CHECK(kink() > deg(45));  // C = +1: the tangents swap, an inverted corner
}

TEST_CASE("tcbBiasShiftsTheOvershootToOneSide") {
  // A step: flat, rise, flat. bias +1 carries the rise on past the top key (overshoot after it),
  // bias -1 anticipates the flat part (overshoot before the top key shows as undershoot before).
  std::vector<TcbKey<float>> keys = {{0, 0.0f, {}}, {1, 0.0f, {}}, {2, 1.0f, {}}, {3, 1.0f, {}}, {4, 1.0f, {}}};
  auto maxAfter = [&]() {
    float m = -1e9f;
    for (float t = 2.0f; t <= 3.0f; t += 0.01f) m = std::max(m, sampleTcb(std::span<const TcbKey<float>>(keys), t));
    return m;
  };
  auto maxBefore = [&]() {
    float m = -1e9f;
    for (float t = 1.0f; t <= 2.0f; t += 0.01f) m = std::max(m, sampleTcb(std::span<const TcbKey<float>>(keys), t));
    return m;
  };
  keys[2].tcb.bias = 1.0f;
  const float after_plus = maxAfter();
  keys[2].tcb.bias = -1.0f;
  const float after_minus = maxAfter();
  CHECK(after_plus > 1.05f);                  // Nachlauf: overshoot after the key
  CHECK(after_minus <= 1.0f + 1e-4f);         // none after with bias -1
  CHECK(maxBefore() <= 1.0f + 1e-4f);
  CHECK(after_plus > after_minus);
}

TEST_CASE("tcbBiasMinusOneAnticipatesBeforeTheKey") {
  // Flat, then a rise after key 2: bias -1 at key 2 takes the next segment's direction early, so
  // the curve dips below the flat part before the key (Vorlauf); bias +1 does not.
  std::vector<TcbKey<float>> keys = {{0, 0.0f, {}}, {1, 0.0f, {}}, {2, 0.0f, {}}, {3, 1.0f, {}}, {4, 1.0f, {}}};
  auto minBefore = [&]() {
    float m = 1e9f;
    for (float t = 1.0f; t <= 2.0f; t += 0.01f) m = std::min(m, sampleTcb(std::span<const TcbKey<float>>(keys), t));
    return m;
  };
  keys[2].tcb.bias = -1.0f;
  CHECK(minBefore() < -0.05f);
  keys[2].tcb.bias = 1.0f;
  CHECK(minBefore() >= -1e-4f);
}

TEST_CASE("slerpHasConstantAngularVelocityAndShortestPath") {
  const glm::quat a = glm::angleAxis(0.0f, glm::vec3(0, 1, 0));
  const glm::quat b = glm::angleAxis(deg(120), glm::vec3(0, 1, 0));
  for (float t : {0.25f, 0.5f, 0.75f}) {
    CHECK(rotationDistance(slerp(a, b, t), a) == doctest::Approx(t * deg(120)).epsilon(1e-3));
  }
  // -b is the same rotation: slerp must not take the long way.
  CHECK(rotationDistance(slerp(a, -b, 0.5f), a) == doctest::Approx(deg(60)).epsilon(1e-3));
  CHECK(rotationDistance(nlerp(a, -b, 0.5f), a) == doctest::Approx(deg(60)).epsilon(1e-3));
  CHECK(rotationDistance(slerp(a, b, 0.0f), a) < 1e-4f);
  CHECK(rotationDistance(slerp(a, b, 1.0f), b) < 1e-4f);
}

TEST_CASE("quaternionTcbInterpolatesKeysSmoothly") {
  std::vector<TcbKey<glm::quat>> keys = {
      {0.0f, glm::angleAxis(0.0f, glm::vec3(0, 0, 1)), {}},
      {0.5f, glm::angleAxis(deg(60), glm::vec3(0, 0, 1)), {}},
      {1.5f, -glm::angleAxis(deg(90), glm::normalize(glm::vec3(1, 0, 1))), {}},  // sign flipped on purpose
      {2.0f, glm::angleAxis(deg(30), glm::vec3(1, 0, 0)), {}}};
  const std::span<const TcbKey<glm::quat>> s(keys);
  for (const auto& k : keys) CHECK(rotationDistance(sampleTcb(s, k.time_s), k.value) < 1e-3f);
  // Smooth through the middle keys: angular velocity from the left equals that from the right.
  for (float t : {0.5f, 1.5f}) {
    const float h = 1e-3f;
    const glm::quat q = sampleTcb(s, t);
    const glm::quat id(1, 0, 0, 0);
    const glm::vec3 wl = logUnit(alignHemisphere(glm::conjugate(sampleTcb(s, t - h)) * q, id)) / h;
    const glm::vec3 wr = logUnit(alignHemisphere(glm::conjugate(q) * sampleTcb(s, t + h), id)) / h;
    CHECK(glm::length(wl - wr) < 0.05f * glm::length(wr));
  }
  // No jump across the flipped key: consecutive samples stay close.
  glm::quat prev = sampleTcb(s, 0.0f);
  for (float t = 0.01f; t <= 2.0f; t += 0.01f) {
    const glm::quat q = sampleTcb(s, t);
    CHECK(rotationDistance(prev, q) < deg(5));
    prev = q;
  }
}

}  // TEST_SUITE
