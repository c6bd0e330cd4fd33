// The general motion rules of realization, on documents that exercise every behaviour family:
// no pop, slow-in/slow-out (bounded angular acceleration), joint limits, determinism.
#include <doctest/doctest.h>

#include <algorithm>

#include "character/gltf_writer.h"
#include "tests/realizer/harness.h"

using namespace anima;
using namespace anima::test;
using B = character::HumanBone;

namespace {

const char* kEveryFamily =
    R"(<speech id="s1"><text>Welcome to my <sync id="t1"/>humble abode. It is <sync id="t2"/>small, but it is mine.</text></speech>
       <gesture id="g1" lexeme="BEAT" mode="RIGHT_HAND" stroke="s1:t1"/>
       <gesture id="g2" lexeme="OPEN" stroke="s1:t2"/>
       <head id="h1" lexeme="NOD" repetition="2" start="s1:end"/>
       <head id="h2" lexeme="SHAKE" repetition="2" start="5.0"/>
       <gaze id="z1" target="left" influence="WAIST" start="0.5" ready="1.0" relax="2.5" end="3.0"/>
       <pointing id="p1" target="redbox" start="3.0"/>
       <gaze id="z2" target="right" influence="WHOLE" start="6.5" ready="7.3" relax="8.0" end="8.6"/>
       <posture id="po1" start="9.0" end="12.0"><stance type="SITTING"/></posture>
       <locomotion id="l1" target="left" start="12.5" end="15.5"/>)";

struct Violations {
  int pop = 0, accel = 0;
  float worst_step = 0, worst_accel = 0;
};

Violations motionRules(const Sampled& s) {
  Violations v;
  for (int b = 0; b < character::kHumanBoneCount; ++b) {
    if (s.rig.bone[static_cast<size_t>(b)] < 0) continue;
    const bool eye = b == static_cast<int>(B::leftEye) || b == static_cast<int>(B::rightEye);
    glm::vec3 prev_w(0.0f);
    for (size_t f = 1; f < s.frames(); ++f) {
      const glm::vec3 w = rotvec(s.local[f][static_cast<size_t>(b)] * glm::conjugate(s.local[f - 1][static_cast<size_t>(b)]));
      const float step = glm::length(w) * 57.2957795f;
      v.worst_step = std::max(v.worst_step, eye ? 0.0f : step);
      if (step > (eye ? 35.0f : 20.0f)) ++v.pop;
      if (f > 1 && !eye) {
        const float acc = glm::length(w - prev_w) * 57.2957795f;
        v.worst_accel = std::max(v.worst_accel, acc);
        if (acc > 8.0f) ++v.accel;
      }
      prev_w = w;
    }
  }
  return v;
}

}  // namespace

TEST_SUITE("realizer") {

TEST_CASE("everyBehaviourFamilyMovesWithoutPopsAndWithBoundedAcceleration") {
  const Sampled s = realizeDefault(bml(kEveryFamily));
  REQUIRE(s.frames() > 400);
  CHECK(s.realized.realized >= 10);
  const Violations v = motionRules(s);
  INFO("worst step " << v.worst_step << " deg/frame, worst accel " << v.worst_accel << " deg/frame^2");
  CHECK(v.pop == 0);
  CHECK(v.accel == 0);
}

TEST_CASE("aCutBetweenBehavioursIsSmoothedByTheFilterNotPassedThrough") {
  // Two gestures on the same hand, the second taking over mid-stroke: the raw targets jump,
  // the realized motion must not.
  const Sampled s = realizeDefault(bml(R"(<gesture id="g1" lexeme="WAVE" start="0.2" end="2.0"/>
                                          <gesture id="g2" lexeme="STOP" start="0.9" end="2.4"/>)"));
  const Violations v = motionRules(s);
  CHECK(v.pop == 0);
  CHECK(v.accel == 0);
}

TEST_CASE("elbowsKneesAndHeadStayWithinTheirLimits") {
  const Sampled s = realizeDefault(bml(kEveryFamily));
  float worst_elbow = 0, worst_knee = 0, worst_head = 0;
  for (size_t f = 0; f < s.frames(); ++f) {
    for (B b : {B::leftLowerArm, B::rightLowerArm}) worst_elbow = std::max(worst_elbow, angleDeg(s.local[f][static_cast<size_t>(b)] * glm::conjugate(s.local[0][static_cast<size_t>(b)])));
    for (B b : {B::leftLowerLeg, B::rightLowerLeg}) worst_knee = std::max(worst_knee, angleDeg(s.local[f][static_cast<size_t>(b)]));
    worst_head = std::max(worst_head, angleDeg(glm::conjugate(s.rot(f, B::upperChest)) * s.rot(f, B::head)));
  }
  CHECK(worst_elbow <= 160.0f);
  CHECK(worst_knee <= 160.0f);
  CHECK(worst_head <= 80.0f);
  // And they did move: a realizer that holds still passes the limits trivially.
  CHECK(worst_knee > 45.0f);
  CHECK(worst_head > 10.0f);
}

TEST_CASE("sameInputAndSeedGiveTheSameBytesAndAnotherSeedChangesTheIdleMotion") {
  const std::string doc = bml(R"(<gaze id="z1" target="left" start="0.5" end="2.0"/>)");
  realizer::RealizeOptions a, c;
  c.seed = 7;
  const Sampled s1 = realizeDefault(doc, a), s2 = realizeDefault(doc, a), s3 = realizeDefault(doc, c);
  auto glb = [](const Sampled& s) { return character::writeGlb(character::defaultCharacter(), &s.realized.animation).value(); };
  CHECK(glb(s1) == glb(s2));
  CHECK(glb(s1) != glb(s3));
}

TEST_CASE("withoutIdleThePoseChangesOnlyWhereBehavioursAct") {
  realizer::RealizeOptions o;
  o.idle = false;
  const Sampled s = realizeDefault(bml(R"(<head id="h1" lexeme="NOD" start="1.0"/>)"), o);
  const size_t before = s.frameAt(0.9);
  for (size_t f = 1; f < before; ++f)
    for (int b = 0; b < character::kHumanBoneCount; ++b)
      {
        CAPTURE(f);
        CAPTURE(b);
        REQUIRE(angleDeg(s.local[f][static_cast<size_t>(b)] * glm::conjugate(s.local[0][static_cast<size_t>(b)])) < 1e-3f);
      }
  // The arms never move: nothing acts on them.
  for (size_t f = 0; f < s.frames(); ++f)
    CHECK(glm::length(s.pos(f, B::rightHand) - s.pos(0, B::rightHand)) < 1e-4f);
  // With idle, the chest breathes.
  const Sampled idle = realizeDefault(bml(R"(<head id="h1" lexeme="NOD" start="1.0"/>)"));
  float chest = 0;
  for (size_t f = 0; f < idle.frames(); ++f) chest = std::max(chest, angleDeg(idle.local[f][static_cast<size_t>(B::chest)] * glm::conjugate(idle.local[0][static_cast<size_t>(B::chest)])));
  CHECK(chest > 0.3f);
}

TEST_CASE("theDefaultCharacterStandsInARestPoseNotItsTPose") {
  const Sampled s = realizeDefault(bml(R"(<head id="h1" lexeme="NOD" start="0.5"/>)"));
  // Arms down: the hands well below the shoulders, beside the hips, from frame 0.
  for (B hand : {B::leftHand, B::rightHand}) {
    CHECK(s.pos(0, hand).y < s.pos(0, B::hips).y + 0.15f);
    CHECK(std::abs(s.pos(0, hand).x) < 0.35f);
  }
  // Elbows slightly bent.
  CHECK(angleDeg(s.local[0][static_cast<size_t>(B::rightLowerArm)]) > 5.0f);
}

}  // TEST_SUITE
