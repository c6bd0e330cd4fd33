#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "body/clip.h"
#include "body/fk.h"
#include "body/pose.h"
#include "body/skeleton.h"
#include "test_util.h"

using namespace anima::body;
using anima::body::test::deg;
using anima::body::test::rotationDistance;

namespace {

// hips -> spine -> head, hips -> leg.
Skeleton smallSkeleton() {
  Skeleton s;
  s.names = {"hips", "spine", "head", "leg"};
  s.parents = {-1, 0, 1, 0};
  s.rest_local.resize(4);
  s.rest_local[0].translation = {0, 1, 0};
  s.rest_local[1].translation = {0, 0.2f, 0};
  s.rest_local[2].translation = {0, 0.3f, 0};
  s.rest_local[3].translation = {0.1f, -0.1f, 0};
  return s;
}

RawClip turningClip() {
  RawClip raw;
  raw.duration_s = 2.0f;
  raw.joints.resize(4);
  raw.joints[1].rotations = {{0.0f, glm::angleAxis(0.0f, glm::vec3(0, 1, 0))},
                             {1.0f, glm::angleAxis(deg(90), glm::vec3(0, 1, 0))},
                             {2.0f, glm::angleAxis(deg(180), glm::vec3(0, 1, 0))}};
  raw.joints[0].translations = {{0.0f, {0, 1, 0}}, {2.0f, {2, 1, 0}}};
  raw.scalars.push_back({"jawOpen", {{0.0f, 0.0f}, {1.0f, 1.0f}}});
  return raw;
}

}  // namespace

TEST_SUITE("body") {

TEST_CASE("skeletonValidateRejectsEachBadInput") {
  Skeleton s = smallSkeleton();
  CHECK(validate(s));
  Skeleton a = s;
  a.names.pop_back();
  CHECK(validate(a).error == SkeletonError::kSizeMismatch);
  Skeleton b = s;
  b.parents[1] = 2;
  CHECK(validate(b).error == SkeletonError::kParentNotBefore);
  CHECK(validate(b).joint == 1);
  Skeleton c = s;
  c.names[3] = "hips";
  CHECK(validate(c).error == SkeletonError::kDuplicateName);
  Skeleton d = s;
  d.rest_local[2].translation.x = NAN;
  CHECK(validate(d).error == SkeletonError::kNotFinite);
  CHECK(findJoint(s, "head") == 2);
  CHECK(findJoint(s, "tail") == -1);
}

TEST_CASE("depthFirstOrderPutsParentsBeforeChildren") {
  const std::vector<int> parents = {2, -1, 1, 2, 0};  // 1 -> 2 -> {0 -> 4, 3}
  std::vector<int> order;
  REQUIRE(depthFirstOrder(parents, order));
  CHECK(order == std::vector<int>{1, 2, 0, 4, 3});
  const std::vector<int> cycle = {1, 0};
  CHECK_FALSE(depthFirstOrder(cycle, order));
}

TEST_CASE("localToModelComposesDownTheHierarchy") {
  Skeleton s = smallSkeleton();
  std::vector<Transform> local = s.rest_local;
  local[0].rotation = glm::angleAxis(deg(90), glm::vec3(0, 0, 1));  // hips tilt: children swing
  std::vector<glm::mat4> model(4);
  LocalToModelJob job{s.parents, local, glm::mat4(1.0f), model};
  REQUIRE(job.run());
  // Head is 0.5 m above hips along hips' +Y, which now points to -X.
  CHECK(glm::length(glm::vec3(model[2][3]) - glm::vec3(-0.5f, 1.0f, 0.0f)) < 1e-5f);
  for (int i = 0; i < 4; ++i) {
    glm::mat4 ref = toMatrix(local[i]);
    for (int p = s.parents[i]; p >= 0; p = s.parents[p]) ref = toMatrix(local[p]) * ref;
    for (int c = 0; c < 4; ++c) CHECK(glm::length(model[i][c] - ref[c]) < 1e-5f);
  }
  std::vector<Transform> model_trs(4);
  REQUIRE(localToModel(s.parents, local, Transform{}, model_trs));
  CHECK(glm::length(model_trs[2].translation - glm::vec3(model[2][3])) < 1e-5f);
}

TEST_CASE("localToModelValidateRejectsBadOrderAndSizes") {
  Skeleton s = smallSkeleton();
  std::vector<glm::mat4> model(3);
  CHECK_FALSE(LocalToModelJob{s.parents, s.rest_local, glm::mat4(1.0f), model}.validate());
  model.resize(4);
  std::vector<std::int16_t> bad = {-1, 2, 0, 0};
  CHECK_FALSE(LocalToModelJob{bad, s.rest_local, glm::mat4(1.0f), model}.run());
}

TEST_CASE("clipBuildRejectsEachBadInput") {
  Clip clip;
  RawClip raw = turningClip();
  CHECK(buildClip(raw, clip));
  RawClip a = raw;
  a.duration_s = -1.0f;
  CHECK(buildClip(a, clip).error == ClipError::kBadDuration);
  RawClip b = raw;
  b.joints[1].rotations[2].time_s = 0.5f;
  CHECK(buildClip(b, clip).error == ClipError::kKeysNotIncreasing);
  CHECK(buildClip(b, clip).key == 2);
  RawClip c = raw;
  c.joints[0].translations[1].time_s = 3.0f;
  CHECK(buildClip(c, clip).error == ClipError::kKeyOutOfRange);
  RawClip d = raw;
  d.joints[1].rotations[0].value = glm::quat(0, 0, 0, 0);
  CHECK(buildClip(d, clip).error == ClipError::kZeroRotation);
  RawClip e = raw;
  e.scalars[0].keys[0].value = INFINITY;
  const ClipBuildResult re = buildClip(e, clip);
  CHECK(re.error == ClipError::kNotFinite);
  CHECK(re.scalar);
}

TEST_CASE("samplingInterpolatesKeysAndFallsBackToRest") {
  Skeleton s = smallSkeleton();
  Clip clip;
  REQUIRE(buildClip(turningClip(), clip));
  SamplingContext ctx;
  ctx.resize(clip);
  std::vector<Transform> out(4);
  std::vector<float> scalars(1);
  SamplingJob job{&clip, 0.5f, &ctx, s.rest_local, out, scalars};
  REQUIRE(job.run());
  CHECK(rotationDistance(out[1].rotation, glm::angleAxis(deg(45), glm::vec3(0, 1, 0))) < 1e-3f);
  CHECK(glm::length(out[0].translation - glm::vec3(0.5f, 1, 0)) < 1e-5f);
  CHECK(out[2].translation == s.rest_local[2].translation);  // no track: rest
  CHECK(scalars[0] == doctest::Approx(0.5f));
  // Past 90 degrees nlerp stays on the short arc between keys (hemisphere-aligned at build).
  job.time_s = 1.5f;
  REQUIRE(job.run());
  CHECK(rotationDistance(out[1].rotation, glm::angleAxis(deg(135), glm::vec3(0, 1, 0))) < 1e-3f);
  CHECK(scalars[0] == doctest::Approx(1.0f));
  // Backwards jump and clamping.
  job.time_s = 0.25f;
  REQUIRE(job.run());
  CHECK(glm::length(out[0].translation - glm::vec3(0.25f, 1, 0)) < 1e-5f);
  job.time_s = 5.0f;
  REQUIRE(job.run());
  CHECK(glm::length(out[0].translation - glm::vec3(2, 1, 0)) < 1e-5f);
}

TEST_CASE("samplingWithCacheMatchesSamplingWithoutIt") {
  Skeleton s = smallSkeleton();
  Clip clip;
  REQUIRE(buildClip(turningClip(), clip));
  SamplingContext warm, cold;
  warm.resize(clip);
  cold.resize(clip);
  std::vector<Transform> a(4), b(4);
  for (float t = 0.0f; t <= 2.0f; t += 1.0f / 60.0f) {
    REQUIRE(SamplingJob{&clip, t, &warm, s.rest_local, a, {}}.run());
    cold.invalidate();
    REQUIRE(SamplingJob{&clip, t, &cold, s.rest_local, b, {}}.run());
    for (int j = 0; j < 4; ++j) {
      CHECK(std::fabs(glm::dot(a[j].rotation, b[j].rotation)) > 1.0f - 1e-6f);
      CHECK(glm::length(a[j].translation - b[j].translation) < 1e-6f);
    }
  }
}

TEST_CASE("samplingValidateRejectsAContextOfAnotherClip") {
  Skeleton s = smallSkeleton();
  Clip clip, other;
  REQUIRE(buildClip(turningClip(), clip));
  REQUIRE(buildClip(turningClip(), other));
  SamplingContext ctx;
  ctx.resize(other);
  std::vector<Transform> out(4);
  CHECK_FALSE(SamplingJob{&clip, 0.0f, &ctx, s.rest_local, out, {}}.validate());
  ctx.resize(clip);
  CHECK(SamplingJob{&clip, 0.0f, &ctx, s.rest_local, out, {}}.validate());
  CHECK_FALSE(SamplingJob{&clip, NAN, &ctx, s.rest_local, out, {}}.validate());
}

TEST_CASE("blendingNormalisesWeightsAndFillsInRestPose") {
  Skeleton s = smallSkeleton();
  std::vector<Transform> a = s.rest_local, b = s.rest_local, out(4);
  a[1].rotation = glm::angleAxis(deg(0), glm::vec3(0, 1, 0));
  b[1].rotation = -glm::angleAxis(deg(90), glm::vec3(0, 1, 0));  // other hemisphere
  a[0].translation = {0, 1, 0};
  b[0].translation = {2, 1, 0};
  const BlendLayer layers[] = {{a, 3.0f, {}}, {b, 1.0f, {}}};
  BlendingJob job;
  job.layers = layers;
  job.rest_pose = s.rest_local;
  job.out = out;
  REQUIRE(job.run());
  CHECK(glm::length(out[0].translation - glm::vec3(0.5f, 1, 0)) < 1e-5f);
  const float angle = rotationDistance(out[1].rotation, a[1].rotation);
  CHECK(angle > deg(15));
  CHECK(angle < deg(30));  // a quarter of the way, not the long way round
  // Total weight under the threshold: rest pose fills in.
  const BlendLayer faint[] = {{b, 0.02f, {}}};
  job.layers = faint;
  REQUIRE(job.run());
  CHECK(out[0].translation.x == doctest::Approx(2.0f * 0.02f / 0.1f));
}

TEST_CASE("overrideAndAdditiveLayersApplyWithTheirWeightsAndMasks") {
  Skeleton s = smallSkeleton();
  std::vector<Transform> base = s.rest_local, over = s.rest_local, target = s.rest_local, delta(4), out(4);
  over[2].rotation = glm::angleAxis(deg(80), glm::vec3(1, 0, 0));
  over[1].rotation = glm::angleAxis(deg(80), glm::vec3(1, 0, 0));
  const float mask[] = {0, 0, 1, 0};  // head only
  target[1].rotation = glm::angleAxis(deg(20), glm::vec3(0, 0, 1));
  target[0].translation += glm::vec3(0, 0.1f, 0);
  REQUIRE(makeAdditive(target, s.rest_local, delta));
  const BlendLayer layers[] = {{base, 1.0f, {}}};
  const BlendLayer overrides[] = {{over, 0.5f, mask}};
  const BlendLayer additives[] = {{delta, 0.5f, {}}};
  BlendingJob job;
  job.layers = layers;
  job.override_layers = overrides;
  job.additive_layers = additives;
  job.rest_pose = s.rest_local;
  job.out = out;
  REQUIRE(job.run());
  CHECK(rotationDistance(out[2].rotation, glm::quat(1, 0, 0, 0)) == doctest::Approx(deg(40)).epsilon(1e-3));
  CHECK(rotationDistance(out[1].rotation, glm::angleAxis(deg(10), glm::vec3(0, 0, 1))) < 1e-3f);  // masked out, half the additive
  CHECK(out[0].translation.y == doctest::Approx(1.05f));
  const BlendLayer bad[] = {{base, -1.0f, {}}};
  job.layers = bad;
  CHECK_FALSE(job.validate());
}

TEST_CASE("crossFadeGoesFromZeroToOneWithZeroSlopeAtTheEnds") {
  CHECK(crossFadeWeight(0.9f, 1.0f, 0.5f) == 0.0f);
  CHECK(crossFadeWeight(1.25f, 1.0f, 0.5f) == doctest::Approx(0.5f));
  CHECK(crossFadeWeight(2.0f, 1.0f, 0.5f) == 1.0f);
  CHECK(crossFadeWeight(1.0f + 1e-3f, 1.0f, 0.5f) < 1e-4f);
  CHECK(crossFadeWeight(1.0f, 1.0f, 0.0f) == 1.0f);  // a cut
  // Cross-fading two poses: weights w and 1 - w through the blending job.
  Skeleton s = smallSkeleton();
  std::vector<Transform> a = s.rest_local, b = s.rest_local, out(4);
  b[0].translation = {1, 1, 0};
  const float w = crossFadeWeight(1.25f, 1.0f, 0.5f);
  const BlendLayer layers[] = {{a, 1.0f - w, {}}, {b, w, {}}};
  BlendingJob job;
  job.layers = layers;
  job.rest_pose = s.rest_local;
  job.out = out;
  REQUIRE(job.run());
  CHECK(out[0].translation.x == doctest::Approx(0.5f));
}

}  // TEST_SUITE
