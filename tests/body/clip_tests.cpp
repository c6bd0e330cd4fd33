// Clip interpolation modes: STEP, LINEAR / slerp, glTF CUBICSPLINE, Catmull-Rom and TCB tracks,
// sampled through SamplingJob and its per-character context.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "body/clip.h"
#include "body/interpolation.h"
#include "body/transform.h"
#include "test_util.h"

using namespace anima::body;
using anima::body::test::deg;
using anima::body::test::rotationDistance;

namespace {

constexpr Interpolation kAllModes[] = {Interpolation::kStep,        Interpolation::kLinear,
                                       Interpolation::kSlerp,       Interpolation::kCubicSpline,
                                       Interpolation::kCatmullRom,  Interpolation::kTcb};

// Non-uniform key times in a 2 s clip, and values with a sign-flipped rotation key.
const float kTimes[] = {0.0f, 0.4f, 1.0f, 1.3f, 2.0f};
const float kScalars[] = {0.0f, 1.0f, -0.5f, 2.0f, 1.0f};

glm::vec3 position(int k) {
  const glm::vec3 p[] = {{0, 0, 0}, {1, 0.5f, 0}, {1.5f, -1, 0.2f}, {3, 0, 1}, {2, 1, -1}};
  return p[k];
}
glm::quat rotation(int k) {
  const glm::quat q[] = {glm::angleAxis(0.0f, glm::vec3(0, 0, 1)), glm::angleAxis(deg(50), glm::vec3(0, 0, 1)),
                         -glm::angleAxis(deg(100), glm::normalize(glm::vec3(1, 0, 1))),
                         glm::angleAxis(deg(30), glm::vec3(1, 0, 0)),
                         glm::angleAxis(deg(-40), glm::normalize(glm::vec3(0, 1, 1)))};
  return q[k];
}
TcbParams tcb(int k) {
  const TcbParams p[] = {{0.2f, 0.0f, 0.5f}, {-0.3f, 0.0f, 0.4f}, {0.5f, 0.0f, -0.6f}, {0.1f, 0.0f, 0.2f},
                         {0.0f, 0.0f, 0.0f}};
  return p[k];
}

// One joint with rotation and translation tracks, one scalar track, all in `mode`.
RawClip curveClip(Interpolation mode, int keys = 5) {
  RawClip raw;
  raw.duration_s = 2.0f;
  raw.joints.resize(1);
  RawJointTrack& j = raw.joints[0];
  RawScalarTrack s{"jawOpen", {}, {}};
  for (int k = 0; k < keys; ++k) {
    j.rotations.push_back({kTimes[k], rotation(k)});
    j.translations.push_back({kTimes[k], position(k)});
    s.keys.push_back({kTimes[k], kScalars[k]});
  }
  j.rotation_curve.interpolation = j.translation_curve.interpolation = s.curve.interpolation = mode;
  if (mode == Interpolation::kCubicSpline) {
    for (int k = 0; k < keys; ++k) {
      const float f = static_cast<float>(k);
      j.rotation_curve.in_tangents.push_back(glm::quat(0.1f * f, 0.2f, -0.1f, 0.3f));
      j.rotation_curve.out_tangents.push_back(glm::quat(-0.1f, 0.3f, 0.1f * f, 0.0f));
      j.translation_curve.in_tangents.push_back(glm::vec3(1.0f, -f, 0.5f));
      j.translation_curve.out_tangents.push_back(glm::vec3(2.0f, f, -0.5f));
      s.curve.in_tangents.push_back(f - 1.0f);
      s.curve.out_tangents.push_back(2.0f - f);
    }
  }
  if (mode == Interpolation::kTcb) {
    for (int k = 0; k < keys; ++k) {
      j.rotation_curve.tcb.push_back(tcb(k));
      j.translation_curve.tcb.push_back(tcb(k));
      s.curve.tcb.push_back(tcb(k));
    }
  }
  raw.scalars.push_back(s);
  return raw;
}

// A built clip with its context and output buffers.
struct Sampler {
  Clip clip;
  SamplingContext ctx;
  std::vector<Transform> rest, out;
  std::vector<float> scalars;
  explicit Sampler(const RawClip& raw) {
    const ClipBuildResult r = buildClip(raw, clip);
    REQUIRE(r);
    ctx.resize(clip);
    rest.assign(static_cast<std::size_t>(clip.numJoints()), Transform{});
    out.assign(rest.size(), Transform{});
    scalars.assign(static_cast<std::size_t>(clip.numScalarTracks()), 0.0f);
  }
  Sampler(const Sampler&) = delete;
  const Transform& at(float t) {
    REQUIRE(SamplingJob{&clip, t, &ctx, rest, out, scalars}.run());
    return out[0];
  }
  float scalarAt(float t) {
    at(t);
    return scalars[0];
  }
};

// Angular velocity (rad/s, in the rotation's local frame) by a one-sided finite difference.
glm::vec3 angularVelocity(const glm::quat& a, const glm::quat& b, float h) {
  return 2.0f * logUnit(alignHemisphere(glm::conjugate(a) * b, glm::quat(1, 0, 0, 0))) / h;
}

}  // namespace

TEST_SUITE("body") {

TEST_CASE("everyInterpolationModeHitsItsKeys") {
  for (Interpolation mode : kAllModes) {
    CAPTURE(static_cast<int>(mode));
    Sampler s(curveClip(mode));
    for (int k = 0; k < 5; ++k) {
      const Transform& o = s.at(kTimes[k]);
      CHECK(rotationDistance(o.rotation, rotation(k)) < 1e-3f);
      CHECK(glm::length(o.translation - position(k)) < 1e-5f);
      CHECK(s.scalars[0] == doctest::Approx(kScalars[k]).epsilon(1e-5));
    }
  }
}

TEST_CASE("stepHoldsEachKeyUntilTheNext") {
  Sampler s(curveClip(Interpolation::kStep));
  for (int k = 0; k + 1 < 5; ++k) {
    for (float u : {0.0f, 0.3f, 0.999f}) {
      const float t = kTimes[k] + u * (kTimes[k + 1] - kTimes[k]);
      const Transform& o = s.at(t);
      CHECK(rotationDistance(o.rotation, rotation(k)) < 1e-4f);
      CHECK(o.translation == position(k));
      CHECK(s.scalars[0] == kScalars[k]);
    }
  }
  CHECK(s.scalarAt(2.0f) == kScalars[4]);
  CHECK(s.scalarAt(9.0f) == kScalars[4]);  // clamped to the duration
}

TEST_CASE("slerpModeHasConstantAngularSpeedAndLinearDoesNot") {
  RawClip raw;
  raw.duration_s = 1.0f;
  raw.joints.resize(2);
  for (int j = 0; j < 2; ++j) {
    raw.joints[j].rotations = {{0.0f, glm::quat(1, 0, 0, 0)}, {1.0f, glm::angleAxis(deg(150), glm::vec3(0, 1, 0))}};
  }
  raw.joints[0].rotation_curve.interpolation = Interpolation::kSlerp;
  Sampler s(raw);
  s.at(0.25f);
  CHECK(rotationDistance(s.out[0].rotation, glm::quat(1, 0, 0, 0)) == doctest::Approx(deg(37.5f)).epsilon(1e-4));
  CHECK(std::fabs(rotationDistance(s.out[1].rotation, glm::quat(1, 0, 0, 0)) - deg(37.5f)) > deg(2));
}

TEST_CASE("cubicSplineMatchesAHandComputedGltfExample") {
  // glTF 2.0 Appendix C: p(t) = (2t^3 - 3t^2 + 1) v_k + t_d (t^3 - 2t^2 + t) b_k
  //                             + (-2t^3 + 3t^2) v_k+1 + t_d (t^3 - t^2) a_k+1, t_d = t_k+1 - t_k.
  // Keys at 1 s (v 1, out-tangent 2) and 3 s (v 3, in-tangent -1): t_d = 2.
  //   t = 2 s (u 1/2):  0.5 * 1 + 2 * 0.125 * 2 + 0.5 * 3 + 2 * -0.125 * -1 = 2.75
  //   t = 1.5 s (u 1/4): 0.84375 + 2 * 0.140625 * 2 + 0.15625 * 3 + 2 * -0.046875 * -1 = 1.96875
  RawClip raw;
  raw.duration_s = 4.0f;
  RawScalarTrack track{"x", {{1.0f, 1.0f}, {3.0f, 3.0f}}, {}};
  track.curve.interpolation = Interpolation::kCubicSpline;
  track.curve.in_tangents = {1000.0f, -1.0f};   // the first in-tangent is unused
  track.curve.out_tangents = {2.0f, -1000.0f};  // the last out-tangent is unused
  raw.scalars.push_back(track);
  // Rotation: identity -> 90 degrees about z in 1 s, out-tangent (0, 0, 0, 0.5) on z, in-tangent 0.
  //   u = 1/2: w = 0.5 + 0.5 cos45 = 0.853553, z = 0.125 * 0.5 + 0.5 sin45 = 0.416053,
  //   normalised: (w, z) = (0.898899, 0.438156).
  raw.joints.resize(1);
  RawJointTrack& j = raw.joints[0];
  j.rotations = {{0.0f, glm::quat(1, 0, 0, 0)}, {1.0f, glm::angleAxis(deg(90), glm::vec3(0, 0, 1))}};
  j.rotation_curve.interpolation = Interpolation::kCubicSpline;
  j.rotation_curve.in_tangents = {glm::quat(0, 0, 0, 0), glm::quat(0, 0, 0, 0)};
  j.rotation_curve.out_tangents = {glm::quat(0, 0, 0, 0.5f), glm::quat(0, 0, 0, 0)};
  Sampler s(raw);
  CHECK(s.scalarAt(2.0f) == doctest::Approx(2.75f).epsilon(1e-6));
  CHECK(s.scalarAt(1.5f) == doctest::Approx(1.96875f).epsilon(1e-6));
  CHECK(s.scalarAt(0.5f) == 1.0f);  // before the first key: held
  CHECK(s.scalarAt(3.5f) == 3.0f);  // after the last key: held
  const glm::quat q = s.at(0.5f).rotation;
  CHECK(q.w == doctest::Approx(0.8988988f).epsilon(1e-5));
  CHECK(q.z == doctest::Approx(0.4381564f).epsilon(1e-5));
  CHECK(q.x == doctest::Approx(0.0f));
  CHECK(q.y == doctest::Approx(0.0f));
}

TEST_CASE("tcbWithZeroParametersEqualsCatmullRomOnUniformKeys") {
  // Uniform keys every 0.5 s; compare the inner segments with interpolation.h's catmullRom().
  const float v[] = {0.0f, 1.0f, 3.0f, 2.0f, 5.0f};
  RawClip raw;
  raw.duration_s = 2.0f;
  RawScalarTrack zero_tcb{"tcb", {}, {}}, cr{"cr", {}, {}};
  RawJointTrack j;
  for (int k = 0; k < 5; ++k) {
    const float t = 0.5f * static_cast<float>(k);
    zero_tcb.keys.push_back({t, v[k]});
    cr.keys.push_back({t, v[k]});
    j.translations.push_back({t, position(k)});
    j.rotations.push_back({t, rotation(k)});
  }
  zero_tcb.curve.interpolation = Interpolation::kTcb;
  zero_tcb.curve.tcb.assign(5, TcbParams{});
  cr.curve.interpolation = Interpolation::kCatmullRom;
  j.translation_curve.interpolation = Interpolation::kTcb;
  j.rotation_curve.interpolation = Interpolation::kTcb;
  RawJointTrack jcr = j;
  jcr.translation_curve.interpolation = jcr.rotation_curve.interpolation = Interpolation::kCatmullRom;
  raw.joints = {j, jcr};
  raw.scalars = {zero_tcb, cr};
  Sampler s(raw);
  for (int seg = 1; seg <= 2; ++seg) {
    for (float u : {0.1f, 0.35f, 0.5f, 0.8f}) {
      s.at(0.5f * (static_cast<float>(seg) + u));
      const float expect = catmullRom(v[seg - 1], v[seg], v[seg + 1], v[seg + 2], u);
      CHECK(s.scalars[0] == doctest::Approx(expect).epsilon(1e-5));
      CHECK(s.scalars[1] == doctest::Approx(expect).epsilon(1e-5));
      const glm::vec3 pe = catmullRom(position(seg - 1), position(seg), position(seg + 1), position(seg + 2), u);
      CHECK(glm::length(s.out[0].translation - pe) < 1e-5f);
      CHECK(glm::length(s.out[1].translation - pe) < 1e-5f);
      CHECK(rotationDistance(s.out[0].rotation, s.out[1].rotation) < 1e-4f);
    }
  }
}

TEST_CASE("tcbTracksAgreeWithSampleTcbOnUnequalSpacing") {
  Sampler s(curveClip(Interpolation::kTcb));
  std::vector<TcbKey<float>> fk;
  std::vector<TcbKey<glm::vec3>> vk;
  std::vector<TcbKey<glm::quat>> qk;
  for (int k = 0; k < 5; ++k) {
    fk.push_back({kTimes[k], kScalars[k], tcb(k)});
    vk.push_back({kTimes[k], position(k), tcb(k)});
    qk.push_back({kTimes[k], rotation(k), tcb(k)});
  }
  for (float t = 0.0f; t <= 2.0f; t += 0.037f) {
    const Transform& o = s.at(t);
    CHECK(s.scalars[0] == doctest::Approx(sampleTcb(std::span<const TcbKey<float>>(fk), t)).epsilon(1e-4));
    CHECK(glm::length(o.translation - sampleTcb(std::span<const TcbKey<glm::vec3>>(vk), t)) < 1e-4f);
    CHECK(rotationDistance(o.rotation, sampleTcb(std::span<const TcbKey<glm::quat>>(qk), t)) < 1e-3f);
  }
}

TEST_CASE("catmullRomAndTcbWithoutContinuityAreC1AcrossUnequalKeys") {
  // Derivatives just left (h < 0) and right (h > 0) of each inner key, by one-sided differences
  // with Richardson extrapolation (second order: the curves bend hard on the 0.3 s segment).
  const float h = 4e-3f;
  for (Interpolation mode : {Interpolation::kCatmullRom, Interpolation::kTcb}) {
    CAPTURE(static_cast<int>(mode));
    Sampler s(curveClip(mode));
    const auto scalar = [&](float t, float d) {
      const float f = s.scalarAt(t);
      return 2.0f * (s.scalarAt(t + d / 2) - f) / (d / 2) - (s.scalarAt(t + d) - f) / d;
    };
    const auto velocity = [&](float t, float d) {
      const glm::vec3 p = s.at(t).translation;
      return 2.0f * (s.at(t + d / 2).translation - p) / (d / 2) - (s.at(t + d).translation - p) / d;
    };
    const auto angular = [&](float t, float d) {
      const glm::quat q = s.at(t).rotation;
      const auto w = [&](float e) {
        const glm::quat r = s.at(t + e).rotation;
        return e > 0 ? angularVelocity(q, r, e) : angularVelocity(r, q, -e);
      };
      return 2.0f * w(d / 2) - w(d);
    };
    for (int k = 1; k <= 3; ++k) {
      CAPTURE(k);
      const float t = kTimes[k];
      const float left = scalar(t, -h), right = scalar(t, h);
      CHECK(std::fabs(left - right) < 0.01f * (1.0f + std::fabs(right)));
      const glm::vec3 vl = velocity(t, -h), vr = velocity(t, h);
      CHECK(glm::length(vl - vr) < 0.01f * (1.0f + glm::length(vr)));
      const glm::vec3 wl = angular(t, -h), wr = angular(t, h);
      CHECK(glm::length(wl - wr) < 0.01f * (1.0f + glm::length(wr)));
    }
  }
  // The measurement can fail: continuity 0.8 makes a corner at the key.
  RawClip raw = curveClip(Interpolation::kTcb);
  raw.scalars[0].curve.tcb[2] = {0.0f, 0.8f, 0.0f};
  Sampler corner(raw);
  const float t = kTimes[2];
  const float left = (corner.scalarAt(t) - corner.scalarAt(t - 1e-3f)) / 1e-3f;
  const float right = (corner.scalarAt(t + 1e-3f) - corner.scalarAt(t)) / 1e-3f;
  CHECK(std::fabs(left - right) > 0.5f);
}

TEST_CASE("rotationOutputsStayUnitLength") {
  for (Interpolation mode : kAllModes) {
    CAPTURE(static_cast<int>(mode));
    RawClip raw = curveClip(mode);
    if (mode == Interpolation::kCubicSpline) {  // large tangents pull the curve far off the sphere
      for (glm::quat& q : raw.joints[0].rotation_curve.out_tangents) q = q * 40.0f;
    }
    Sampler s(raw);
    for (float t = 0.0f; t <= 2.0f; t += 0.01f) {
      const glm::quat q = s.at(t).rotation;
      CHECK(std::fabs(glm::length(q) - 1.0f) < 1e-5f);
    }
  }
}

TEST_CASE("forwardPlaybackThroughTheContextEqualsRandomAccess") {
  // Many tracks, every mode, different key counts; one context plays forward (with wrap-around),
  // another samples the same times in random order.
  RawClip raw;
  raw.duration_s = 2.0f;
  for (int m = 0; m < 6; ++m) {
    for (int keys : {1, 2, 3, 5}) {
      RawClip one = curveClip(kAllModes[m], keys);
      raw.joints.push_back(one.joints[0]);
      raw.scalars.push_back(one.scalars[0]);
    }
  }
  Sampler forward(raw);
  Sampler shuffled(raw);
  std::vector<float> times;
  for (int i = 0; i < 400; ++i) times.push_back(std::fmod(static_cast<float>(i) / 60.0f, 2.0f));
  std::vector<std::size_t> order(times.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937(7));
  std::vector<std::vector<Transform>> poses(times.size());
  std::vector<std::vector<float>> scalars(times.size());
  for (std::size_t i : order) {
    shuffled.at(times[i]);
    poses[i] = shuffled.out;
    scalars[i] = shuffled.scalars;
  }
  for (std::size_t i = 0; i < times.size(); ++i) {
    forward.at(times[i]);
    for (std::size_t j = 0; j < forward.out.size(); ++j) {
      CHECK(forward.out[j].rotation == poses[i][j].rotation);
      CHECK(forward.out[j].translation == poses[i][j].translation);
    }
    CHECK(forward.scalars == scalars[i]);
  }
}

TEST_CASE("clipBuildRejectsEachBadCurve") {
  Clip clip;
  {
    RawClip raw = curveClip(Interpolation::kLinear);
    raw.joints[0].rotation_curve.interpolation = static_cast<Interpolation>(17);
    const ClipBuildResult r = buildClip(raw, clip);
    CHECK(r.error == ClipError::kBadInterpolation);
    CHECK(r.track == 0);
  }
  {
    RawClip raw = curveClip(Interpolation::kCubicSpline);
    raw.joints[0].translation_curve.in_tangents.pop_back();
    CHECK(buildClip(raw, clip).error == ClipError::kCurveSizeMismatch);
  }
  {
    RawClip raw = curveClip(Interpolation::kCubicSpline);
    raw.scalars[0].curve.out_tangents[3] = NAN;
    const ClipBuildResult r = buildClip(raw, clip);
    CHECK(r.error == ClipError::kNotFinite);
    CHECK(r.key == 3);
    CHECK(r.scalar);
  }
  {
    RawClip raw = curveClip(Interpolation::kTcb);
    raw.scalars[0].curve.tcb.resize(2);
    CHECK(buildClip(raw, clip).error == ClipError::kCurveSizeMismatch);
  }
  {
    RawClip raw = curveClip(Interpolation::kTcb);
    raw.joints[0].rotation_curve.tcb[1].bias = 1.5f;
    const ClipBuildResult r = buildClip(raw, clip);
    CHECK(r.error == ClipError::kBadTcb);
    CHECK(r.key == 1);
  }
  {
    RawClip raw = curveClip(Interpolation::kTcb);
    raw.joints[0].translation_curve.tcb[0].tension = NAN;
    CHECK(buildClip(raw, clip).error == ClipError::kBadTcb);
  }
  // Data for other modes is ignored; empty TCB parameters mean all zero.
  RawClip ok = curveClip(Interpolation::kLinear);
  ok.joints[0].rotation_curve.tcb.resize(2);
  ok.scalars[0].curve.in_tangents.resize(1);
  CHECK(buildClip(ok, clip));
  RawClip empty_tcb = curveClip(Interpolation::kCatmullRom);
  empty_tcb.scalars[0].curve.interpolation = Interpolation::kTcb;
  CHECK(buildClip(empty_tcb, clip));
}

}  // TEST_SUITE
