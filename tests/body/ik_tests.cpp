#include <doctest/doctest.h>

#include <initializer_list>

#include <random>
#include <vector>

#include "body/fk.h"
#include "body/gaze.h"
#include "body/ik.h"
#include "body/skeleton.h"
#include "test_util.h"

using namespace anima::body;
using anima::body::test::deg;
using anima::body::test::finite;
using anima::body::test::rotationDistance;

namespace {

struct Arm {
  glm::vec3 start{0, 0, 0}, mid{0.3f, 0, 0}, end{0.55f, 0, 0};  // upper arm 0.3 m, forearm 0.25 m
};

TwoBoneIKResult solveTwoBone(const Arm& a, const glm::vec3& target, const glm::vec3& pole) {
  TwoBoneIKResult r;
  TwoBoneIKJob job{a.start, a.mid, a.end, target, pole, 1.0f, &r};
  REQUIRE(job.run());
  return r;
}

// A 4-joint chain along +Y, 0.25 m links.
struct Chain4 {
  glm::quat rot[4] = {{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
  glm::vec3 off[4] = {{0, 0.25f, 0}, {0, 0.25f, 0}, {0, 0.25f, 0}, {0, 0.25f, 0}};
  IkChain chain() { return IkChain{{0, 0, 0}, {1, 0, 0, 0}, rot, off, {}}; }
};

glm::vec3 endOf(const IkChain& c) {
  glm::vec3 p[kMaxChainJoints + 1];
  REQUIRE(chainPositions(c, std::span(p, c.local_rotations.size() + 1)));
  return p[c.local_rotations.size()];
}

// 7-DOF arm: shoulder (X, Y, Z), elbow (X), wrist (X, Y, Z); links 0.3, 0.25, 0.08 m along +Y.
struct Arm7 {
  glm::quat rest[3] = {{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}};
  glm::vec3 off[3] = {{0, 0.3f, 0}, {0, 0.25f, 0}, {0, 0.08f, 0}};
  Dof dofs[7] = {{0, 0, -3.1f, 3.1f}, {0, 1, -3.1f, 3.1f}, {0, 2, -3.1f, 3.1f}, {1, 0, 0.0f, 2.6f},
                 {2, 0, -1.2f, 1.2f}, {2, 1, -0.5f, 0.5f}, {2, 2, -0.8f, 0.8f}};
  float angles[7] = {0, 0, 0, 0.1f, 0, 0, 0};
  DofChain chain() { return DofChain{{0, 0, 0}, {1, 0, 0, 0}, rest, off, dofs, angles}; }
};

}  // namespace

TEST_SUITE("body") {

TEST_CASE("twoBoneReachesReachableTargetsWithinOneMillimetre") {
  const Arm a;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int tried = 0;
  while (tried < 200) {
    const glm::vec3 t(u(rng), u(rng), u(rng));
    const float d = glm::length(t);
    if (d < 0.06f || d > 0.54f) continue;  // reachable: |l1 - l2| < d < l1 + l2
    ++tried;
    const glm::vec3 pole(u(rng), u(rng), u(rng));
    const TwoBoneIKResult r = solveTwoBone(a, t, pole);
    CHECK(glm::length(r.end - t) < 1e-3f);
    CHECK(r.reached);
    // Bone lengths are preserved by construction (rotations only).
    const glm::vec3 mid = a.start + r.start_correction * (a.mid - a.start);
    CHECK(glm::length(mid - a.start) == doctest::Approx(0.3f).epsilon(1e-4));
    CHECK(glm::length(r.end - mid) == doctest::Approx(0.25f).epsilon(1e-4));
  }
}

TEST_CASE("twoBoneBendsTheMidJointTowardsThePole") {
  const Arm a;
  const glm::vec3 target(0.35f, 0.0f, 0.0f);
  for (const glm::vec3 pole : {glm::vec3(0, 1, 0), glm::vec3(0, -1, 0), glm::vec3(0, 0, 1)}) {
    const TwoBoneIKResult r = solveTwoBone(a, target, pole);
    const glm::vec3 mid = a.start + r.start_correction * (a.mid - a.start);
    const glm::vec3 off_axis = mid - glm::vec3(mid.x, 0, 0);
    CHECK(glm::dot(glm::normalize(off_axis), pole) > 0.999f);
  }
}

TEST_CASE("twoBoneUnreachableTargetGivesTheFullyExtendedNearestPose") {
  const Arm a;
  const glm::vec3 target(0.3f, 1.0f, 0.4f);  // 1.1 m away, chain is 0.55 m
  const TwoBoneIKResult r = solveTwoBone(a, target, {0, 0, 1});
  CHECK_FALSE(r.reached);
  const glm::vec3 expected = glm::normalize(target) * 0.55f;
  CHECK(glm::length(r.end - expected) < 1e-3f);
  // Too close (inside |l1 - l2|): folded, pointing at the target.
  const TwoBoneIKResult c = solveTwoBone(a, {0.0f, 0.02f, 0.0f}, {0, 0, 1});
  CHECK(glm::length(c.end - glm::vec3(0, 0.05f, 0)) < 1e-3f);
}

TEST_CASE("twoBoneDegenerateInputsGiveNoNaN") {
  const Arm a;
  // Target at the root.
  TwoBoneIKResult r = solveTwoBone(a, a.start, {0, 1, 0});
  CHECK(finite(r.end));
  CHECK(finite(r.start_correction));
  CHECK(finite(r.mid_correction));
  // Pole colinear with the start-target axis, and straight arm.
  r = solveTwoBone(a, {0.4f, 0, 0}, {2.0f, 0, 0});
  CHECK(finite(r.end));
  CHECK(glm::length(r.end - glm::vec3(0.4f, 0, 0)) < 1e-3f);
  // Zero-length bones.
  TwoBoneIKJob job{a.start, a.start, a.end, {0, 0.5f, 0}, {0, 0, 1}, 1.0f, &r};
  REQUIRE(job.run());
  CHECK(finite(r.end));
  job.mid = a.end;
  REQUIRE(job.run());
  CHECK(finite(r.end));
  job = TwoBoneIKJob{a.start, a.start, a.start, {0, 0.5f, 0}, {0, 0, 1}, 1.0f, &r};
  REQUIRE(job.run());
  CHECK(finite(r.end));
  // Folded arm (end back on start) and target behind it.
  job = TwoBoneIKJob{{0, 0, 0}, {0.3f, 0, 0}, {0.05f, 0, 0}, {-0.3f, 0.1f, 0}, {0, 0, 1}, 1.0f, &r};
  REQUIRE(job.run());
  CHECK(finite(r.end));
  CHECK(glm::length(r.end - glm::vec3(-0.3f, 0.1f, 0)) < 1e-3f);
  // NaN input is rejected, not propagated.
  job.target.x = NAN;
  CHECK_FALSE(job.run());
}

TEST_CASE("twoBoneWeightZeroLeavesThePoseUnchanged") {
  const Arm a;
  TwoBoneIKResult r;
  REQUIRE(TwoBoneIKJob{a.start, a.mid, a.end, {0.1f, 0.3f, 0}, {0, 0, 1}, 0.0f, &r}.run());
  CHECK(glm::length(r.end - a.end) < 1e-6f);
}

TEST_CASE("applyModelRotationTurnsTheJointInModelSpace") {
  const glm::quat parent = glm::angleAxis(deg(40), glm::vec3(0, 0, 1));
  const glm::quat local = glm::angleAxis(deg(25), glm::vec3(1, 0, 0));
  const glm::quat dq = glm::angleAxis(deg(30), glm::vec3(0, 1, 0));
  const glm::quat new_local = applyModelRotation(parent, local, dq);
  CHECK(rotationDistance(parent * new_local, dq * parent * local) < 1e-5f);
}

TEST_CASE("ccdReachesReachableTargetsWithinOneMillimetre") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.7f, 0.7f);
  int reached = 0;
  for (int i = 0; i < 50; ++i) {
    Chain4 c;
    c.rot[1] = glm::angleAxis(0.3f, glm::vec3(1, 0, 0));  // a slight bend to start from
    IkChain chain = c.chain();
    const glm::vec3 t(u(rng), std::fabs(u(rng)), u(rng));
    if (glm::length(t) > 0.95f || glm::length(t) < 0.1f) {
      --i;
      continue;
    }
    IkResult res;
    REQUIRE(CcdJob{&chain, t, 100, 1e-4f, 3.14159265f, &res}.run());
    CHECK(glm::length(endOf(chain) - t) == doctest::Approx(res.error_m).epsilon(1e-3));
    reached += res.error_m < 1e-3f;
  }
  CHECK(reached == 50);
}

TEST_CASE("ccdUnreachableTargetStretchesTheChainTowardsIt") {
  Chain4 c;
  c.rot[2] = glm::angleAxis(0.5f, glm::vec3(0, 0, 1));
  IkChain chain = c.chain();
  const glm::vec3 t(2.0f, 1.0f, 0.0f);
  IkResult res;
  REQUIRE(CcdJob{&chain, t, 200, 1e-4f, 3.14159265f, &res}.run());
  CHECK(glm::length(endOf(chain) - glm::normalize(t) * 1.0f) < 1e-2f);
  CHECK(res.error_m == doctest::Approx(glm::length(t) - 1.0f).epsilon(1e-2));
}

TEST_CASE("ccdNeverExceedsJointLimits") {
  JointLimit lim[4];
  for (auto& l : lim) {
    l.type = LimitType::kEuler;
    l.order = EulerOrder::XYZ;
    l.min_rad = {deg(-30), deg(-10), deg(-45)};
    l.max_rad = {deg(30), deg(10), deg(5)};
  }
  lim[0].type = LimitType::kSwingTwist;
  lim[0].twist_axis = {0, 1, 0};
  lim[0].twist_min_rad = deg(-20);
  lim[0].twist_max_rad = deg(20);
  lim[0].swing_max_rad = deg(35);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 40; ++i) {
    Chain4 c;
    IkChain chain = c.chain();
    chain.limits = lim;
    REQUIRE(CcdJob{&chain, {u(rng), u(rng), u(rng)}, 20, 1e-4f, deg(30), nullptr}.run());
    for (int j = 0; j < 4; ++j) {
      CHECK(withinLimit(c.rot[j], lim[j], 1e-3f));
      CHECK(finite(c.rot[j]));
    }
  }
}

TEST_CASE("ccdDegenerateTargetsGiveNoNaN") {
  Chain4 c;
  IkChain chain = c.chain();
  REQUIRE(CcdJob{&chain, {0, 0, 0}, 10, 1e-4f, 3.14159265f, nullptr}.run());  // at the root
  for (const auto& q : c.rot) CHECK(finite(q));
  Chain4 z;
  for (auto& o : z.off) o = glm::vec3(0);  // zero-length links
  IkChain zc = z.chain();
  REQUIRE(CcdJob{&zc, {0.5f, 0.5f, 0}, 10, 1e-4f, 3.14159265f, nullptr}.run());
  for (const auto& q : z.rot) CHECK(finite(q));
  Chain4 s;
  IkChain sc = s.chain();
  REQUIRE(CcdJob{&sc, {0, -2.0f, 0}, 50, 1e-4f, deg(60), nullptr}.run());  // straight behind
  for (const auto& q : s.rot) CHECK(finite(q));
  CHECK(glm::length(endOf(sc) - glm::vec3(0, -1.0f, 0)) < 1e-2f);
}

TEST_CASE("jacobianReachesReachableTargetsWithinOneMillimetre") {
  // Reachable by construction: each target is the end effector of random angles within limits.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  int reached = 0;
  const int tried = 40;
  for (int i = 0; i < tried; ++i) {
    Arm7 a;
    for (int d = 0; d < 7; ++d) {
      const float range = glm::min(a.dofs[d].max_rad - a.dofs[d].min_rad, 2.0f);
      const float mid = 0.5f * (a.dofs[d].min_rad + a.dofs[d].max_rad);
      a.angles[d] = mid + (u(rng) - 0.5f) * range;
    }
    const glm::vec3 t = dofEndEffector(a.chain());
    Arm7 b;  // start from the default pose
    DofChain c = b.chain();
    IkResult res;
    REQUIRE(JacobianIkJob{&c, t, 200, 0.02f, 1e-4f, 0.5f, &res}.run());
    CHECK(glm::length(dofEndEffector(c) - t) == doctest::Approx(res.error_m).epsilon(1e-3));
    reached += res.error_m < 1e-3f;
    if (res.error_m >= 1e-3f) MESSAGE("target ", t.x, " ", t.y, " ", t.z, " error ", res.error_m);
    for (int d = 0; d < 7; ++d) {
      CHECK(b.angles[d] >= b.dofs[d].min_rad);
      CHECK(b.angles[d] <= b.dofs[d].max_rad);
    }
  }
  CHECK(reached == tried);
}

TEST_CASE("jacobianUnreachableTargetStretchesTowardsIt") {
  Arm7 a;
  DofChain c = a.chain();
  const glm::vec3 t(0.0f, 1.5f, 1.5f);
  IkResult res;
  REQUIRE(JacobianIkJob{&c, t, 300, 0.05f, 1e-4f, 0.5f, &res}.run());
  CHECK(glm::length(dofEndEffector(c) - glm::normalize(t) * 0.63f) < 1e-2f);
}

TEST_CASE("jacobianDegenerateTargetsGiveNoNaN") {
  Arm7 a;
  for (float& x : a.angles) x = 0.0f;  // fully straight: singular Jacobian rows
  DofChain c = a.chain();
  REQUIRE(JacobianIkJob{&c, {0, 0, 0}, 20, 0.05f, 1e-4f, 0.5f, nullptr}.run());
  for (float x : a.angles) CHECK(std::isfinite(x));
  REQUIRE(JacobianIkJob{&c, {0, 5.0f, 0}, 20, 0.05f, 1e-4f, 0.5f, nullptr}.run());
  for (float x : a.angles) CHECK(std::isfinite(x));
  Arm7 z;
  for (auto& o : z.off) o = glm::vec3(0);
  DofChain zc = z.chain();
  REQUIRE(JacobianIkJob{&zc, {0.2f, 0.2f, 0}, 20, 0.05f, 1e-4f, 0.5f, nullptr}.run());
  for (float x : z.angles) CHECK(std::isfinite(x));
  Dof unsorted[2] = {{1, 0}, {0, 0}};
  float ang[2] = {0, 0};
  DofChain bad{{0, 0, 0}, {1, 0, 0, 0}, a.rest, a.off, unsorted, ang};
  CHECK_FALSE(JacobianIkJob{&bad, {0, 0.3f, 0}}.validate());
}

TEST_CASE("swingTwistLimitClampsEachPartSeparately") {
  JointLimit l;
  l.type = LimitType::kSwingTwist;
  l.twist_axis = {0, 1, 0};
  l.twist_min_rad = deg(-10);
  l.twist_max_rad = deg(10);
  l.swing_max_rad = deg(20);
  const glm::quat q = glm::angleAxis(deg(50), glm::vec3(1, 0, 0)) * glm::angleAxis(deg(40), glm::vec3(0, 1, 0));
  CHECK_FALSE(withinLimit(q, l));
  const glm::quat c = applyLimit(q, l);
  CHECK(withinLimit(c, l, 1e-4f));
  glm::quat swing, twist;
  swingTwist(c, l.twist_axis, swing, twist);
  CHECK(rotationDistance(twist, glm::quat(1, 0, 0, 0)) == doctest::Approx(deg(10)).epsilon(1e-3));
  CHECK(rotationDistance(swing, glm::quat(1, 0, 0, 0)) == doctest::Approx(deg(20)).epsilon(1e-3));
}

TEST_CASE("gazeTurnsTheHeadToTheTargetAndSharesTheTurnDownTheSpine") {
  // spine -> chest -> neck -> head, each 0.15 m up; eyes 0.1 m above and 0.08 m in front of head.
  Skeleton s;
  s.names = {"hips", "spine", "chest", "neck", "head", "leftEye", "rightEye"};
  s.parents = {-1, 0, 1, 2, 3, 4, 4};
  s.rest_local.resize(7);
  s.rest_local[0].translation = {0, 1.0f, 0};
  for (int j = 1; j <= 4; ++j) s.rest_local[j].translation = {0, 0.15f, 0};
  s.rest_local[5].translation = {0.03f, 0.1f, 0.08f};
  s.rest_local[6].translation = {-0.03f, 0.1f, 0.08f};
  std::vector<Transform> local = s.rest_local;
  std::vector<glm::mat4> model(7);
  REQUIRE(LocalToModelJob{s.parents, local, glm::mat4(1.0f), model}.run());

  const GazeJoint chain[] = {{1, 0.15f}, {2, 0.2f}, {3, 0.4f}, {4, 1.0f}};
  const GazeJoint eyes[] = {{5, 1.0f}, {6, 1.0f}};
  const glm::vec3 target(1.5f, 1.2f, 1.0f);  // to the left, behind-ish side: a big turn
  GazeJob job;
  job.parents = s.parents;
  job.model = model;
  job.chain = chain;
  job.eyes = eyes;
  job.origin_local = {0, 0.1f, 0.08f};
  job.forward_local = {0, 0, 1};
  job.target = target;
  job.local = local;
  REQUIRE(job.run());
  REQUIRE(LocalToModelJob{s.parents, local, glm::mat4(1.0f), model}.run());

  // The face axis points at the target from the origin.
  const glm::vec3 origin = glm::vec3(model[4] * glm::vec4(0, 0.1f, 0.08f, 1));
  const glm::vec3 fwd = glm::normalize(glm::vec3(model[4] * glm::vec4(0, 0, 1, 0)));
  CHECK(glm::dot(fwd, glm::normalize(target - origin)) > std::cos(deg(0.5f)));
  // Each eye looks at the target.
  for (int e : {5, 6}) {
    const glm::vec3 eye_fwd = glm::normalize(glm::vec3(model[e] * glm::vec4(0, 0, 1, 0)));
    CHECK(glm::dot(eye_fwd, glm::normalize(target - glm::vec3(model[e][3]))) > std::cos(deg(0.5f)));
  }
  // Every chain joint took part, the spine least.
  const float spine = rotationDistance(local[1].rotation, glm::quat(1, 0, 0, 0));
  const float neck = rotationDistance(local[3].rotation, glm::quat(1, 0, 0, 0));
  CHECK(spine > deg(1));
  CHECK(neck > spine);
}

TEST_CASE("gazeRespectsMaxAnglesAndDegenerateTargets") {
  Skeleton s;
  s.names = {"neck", "head"};
  s.parents = {-1, 0};
  s.rest_local.resize(2);
  s.rest_local[1].translation = {0, 0.1f, 0};
  std::vector<Transform> local = s.rest_local;
  std::vector<glm::mat4> model(2);
  REQUIRE(LocalToModelJob{s.parents, local, glm::mat4(1.0f), model}.run());
  const GazeJoint chain[] = {{0, 0.5f, deg(10)}, {1, 1.0f, deg(20)}};
  GazeJob job;
  job.parents = s.parents;
  job.model = model;
  job.chain = chain;
  job.target = {0, 0.1f, -3.0f};  // straight behind
  job.local = local;
  REQUIRE(job.run());
  CHECK(rotationDistance(local[0].rotation, glm::quat(1, 0, 0, 0)) <= deg(10) + 1e-4f);
  CHECK(rotationDistance(local[1].rotation, glm::quat(1, 0, 0, 0)) <= deg(20) + 1e-4f);
  job.target = glm::vec3(model[1][3]);  // at the aim origin itself
  REQUIRE(job.run());
  for (const auto& t : local) CHECK(finite(t.rotation));
}

TEST_CASE("ccdLimitsEachStepToMaxStep") {
  // One joint, one iteration: the single step must stop at max_step_rad about the aiming axis.
  glm::quat rot[1] = {{1, 0, 0, 0}};
  const glm::vec3 off[1] = {{0, 1, 0}};
  IkChain chain{{0, 0, 0}, {1, 0, 0, 0}, rot, off, {}};
  for (const float step_deg : {5.0f, 30.0f, 90.0f}) {
    rot[0] = glm::quat(1, 0, 0, 0);
    REQUIRE(CcdJob{&chain, {1, 0, 0}, 1, 0.0f, deg(step_deg), nullptr}.run());
    CHECK(rotationDistance(rot[0], glm::quat(1, 0, 0, 0)) == doctest::Approx(deg(step_deg)).epsilon(1e-4));
    const glm::vec3 e = endOf(chain);  // turned about -Z, towards +X
    CHECK(e.x == doctest::Approx(std::sin(deg(step_deg))).epsilon(1e-4));
    CHECK(std::fabs(e.z) < 1e-6f);
  }
  // Antiparallel target: a half turn, clamped as well.
  rot[0] = glm::quat(1, 0, 0, 0);
  REQUIRE(CcdJob{&chain, {0, -1, 0}, 1, 0.0f, deg(20), nullptr}.run());
  CHECK(rotationDistance(rot[0], glm::quat(1, 0, 0, 0)) == doctest::Approx(deg(20)).epsilon(1e-4));
}

TEST_CASE("ccdKeepsLocalRotationsUnitLength") {
  Chain4 c;
  IkChain chain = c.chain();
  REQUIRE(CcdJob{&chain, {0.3f, 0.4f, 0.2f}, 200, 0.0f, 3.14159265f, nullptr}.run());
  for (const auto& q : c.rot) CHECK(glm::length(q) == doctest::Approx(1.0f).epsilon(1e-5));
}

TEST_CASE("gazeAimsAnOffsetOriginExactlyWithOneJoint") {
  // A single head joint with the aim origin far off its pivot: the analytic offset aim must put
  // the target on the face axis (a plain direction aim about the pivot would miss by degrees).
  Skeleton s;
  s.names = {"head"};
  s.parents = {-1};
  s.rest_local.resize(1);
  s.rest_local[0].translation = {0, 1.6f, 0};
  std::vector<Transform> local = s.rest_local;
  std::vector<glm::mat4> model(1);
  REQUIRE(LocalToModelJob{s.parents, local, glm::mat4(1.0f), model}.run());
  const GazeJoint chain[] = {{0, 1.0f}};
  GazeJob job;
  job.parents = s.parents;
  job.model = model;
  job.chain = chain;
  job.origin_local = {0.1f, 0.2f, 0.15f};
  job.local = local;
  for (const glm::vec3 target : {glm::vec3(1.0f, 1.7f, 0.5f), glm::vec3(-0.4f, 2.5f, -0.8f), glm::vec3(0.0f, 1.0f, 3.0f)}) {
    job.target = target;
    REQUIRE(job.run());
    std::vector<glm::mat4> after(1);
    REQUIRE(LocalToModelJob{s.parents, local, glm::mat4(1.0f), after}.run());
    const glm::vec3 origin = glm::vec3(after[0] * glm::vec4(job.origin_local, 1));
    const glm::vec3 fwd = glm::vec3(after[0] * glm::vec4(0, 0, 1, 0));
    CHECK(glm::dot(fwd, target - origin) > 0.0f);
    CHECK(glm::length(glm::cross(fwd, glm::normalize(target - origin))) < std::sin(deg(0.01f)));
    // Idempotent: the job reads the unchanged model pose, so a second run gives the same pose.
    const glm::quat first = local[0].rotation;
    REQUIRE(job.run());
    CHECK(glm::length(glm::vec4(local[0].rotation.x - first.x, local[0].rotation.y - first.y,
                                local[0].rotation.z - first.z, local[0].rotation.w - first.w)) < 1e-6f);
  }
}

TEST_CASE("gazeWeightsShareTheTurn") {
  // Two joints on one pivot line: the lower one with weight 0.5 takes half of the full turn (the
  // normalised lerp is exact at 0.5), the upper one the rest.
  Skeleton s;
  s.names = {"neck", "head"};
  s.parents = {-1, 0};
  s.rest_local.resize(2);
  s.rest_local[1].translation = {0, 0.1f, 0};
  std::vector<Transform> local = s.rest_local;
  std::vector<glm::mat4> model(2);
  REQUIRE(LocalToModelJob{s.parents, local, glm::mat4(1.0f), model}.run());
  const GazeJoint chain[] = {{0, 0.5f}, {1, 1.0f}};
  GazeJob job;
  job.parents = s.parents;
  job.model = model;
  job.chain = chain;
  job.target = {5.0f, 0.1f, 5.0f};  // 45 degrees to the side, at the pivots' height
  job.local = local;
  REQUIRE(job.run());
  CHECK(rotationDistance(local[0].rotation, glm::quat(1, 0, 0, 0)) == doctest::Approx(deg(22.5f)).epsilon(1e-3));
  CHECK(rotationDistance(local[1].rotation, glm::quat(1, 0, 0, 0)) == doctest::Approx(deg(22.5f)).epsilon(1e-3));
  job.weight01 = 0.0f;  // gaze blended out: the pose is unchanged
  REQUIRE(job.run());
  CHECK(std::fabs(local[0].rotation.w - 1.0f) < 1e-6f);
  CHECK(std::fabs(local[1].rotation.w - 1.0f) < 1e-6f);
}

}  // TEST_SUITE
