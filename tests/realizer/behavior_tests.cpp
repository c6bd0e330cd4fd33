// What each behaviour is for, measured on the sampled character: a stroke on its sync point, a
// still hold, the other hand left alone, a return to rest, nods counted, gaze and pointing on
// their targets, a walk that arrives, interruption that retracts.
#include <doctest/doctest.h>

#include <algorithm>

#include "character/gltf_reader.h"
#include "tests/realizer/harness.h"

using namespace anima;
using namespace anima::test;
using B = character::HumanBone;

TEST_SUITE("realizer") {

TEST_CASE("aBeatStrokesOnItsSyncPointHoldsStillAndLeavesTheOtherHandAlone") {
  realizer::RealizeOptions o;
  const Sampled s = realizeDefault(bml(R"(<speech id="s1"><text>This is <sync id="t1"/>really important.</text></speech>
                                          <gesture id="g1" lexeme="BEAT" mode="RIGHT_HAND" stroke="s1:t1"/>)"), o);
  const double stroke = s.sync("g1", "stroke"), stroke_start = s.sync("g1", "strokeStart");
  const double stroke_end = s.sync("g1", "strokeEnd"), relax = s.sync("g1", "relax"), end = s.sync("g1", "end");
  REQUIRE(stroke > stroke_start);
  // The extreme: the hand's lowest point (in the chest's frame) between strokeStart and strokeEnd.
  size_t lowest = s.frameAt(stroke_start);
  for (size_t f = s.frameAt(stroke_start); f <= s.frameAt(stroke_end); ++f)
    if (s.relative(f, B::rightHand, B::chest).y < s.relative(lowest, B::rightHand, B::chest).y) lowest = f;
  CHECK(std::abs(static_cast<double>(lowest) / s.fps - stroke) <= 1.0 / s.fps + 1e-9);
  // The hand moved: the stroke is visible (several centimetres from the rest pose).
  CHECK(glm::length(s.relative(lowest, B::rightHand, B::chest) - s.relative(0, B::rightHand, B::chest)) > 0.1f);
  // Post-stroke hold: still (hand speed under 0.15 m/s in the chest's frame).
  for (size_t f = s.frameAt(stroke_end) + 1; f + 1 <= s.frameAt(relax); ++f) {
    const float speed = glm::length(s.relative(f + 1, B::rightHand, B::chest) - s.relative(f, B::rightHand, B::chest)) * static_cast<float>(s.fps);
    CHECK(speed < 0.15f);
  }
  // The left hand stays where it was (within 3 cm).
  for (size_t f = 0; f < s.frames(); ++f)
    CHECK(glm::length(s.relative(f, B::leftHand, B::chest) - s.relative(0, B::leftHand, B::chest)) < 0.03f);
  // After the end, the right hand is back at rest (within 1 cm of where it started).
  const size_t after = std::min(s.frameAt(end + 0.4), s.frames() - 1);
  CHECK(glm::length(s.relative(after, B::rightHand, B::chest) - s.relative(0, B::rightHand, B::chest)) < 0.01f);
}

TEST_CASE("modeChoosesTheHandAndBothHandsMovesBoth") {
  const Sampled l = realizeDefault(bml(R"(<gesture id="g1" lexeme="BEAT" mode="LEFT_HAND" start="0.2"/>)"));
  const Sampled b = realizeDefault(bml(R"(<gesture id="g1" lexeme="BEAT" mode="BOTH_HANDS" start="0.2"/>)"));
  const size_t f = l.frameAt(l.sync("g1", "stroke"));
  auto moved = [&](const Sampled& s, B hand) { return glm::length(s.relative(f, hand, B::chest) - s.relative(0, hand, B::chest)); };
  CHECK(moved(l, B::leftHand) > 0.1f);
  CHECK(moved(l, B::rightHand) < 0.03f);
  CHECK(moved(b, B::leftHand) > 0.1f);
  CHECK(moved(b, B::rightHand) > 0.1f);
  // Mirror images: the two hands of BOTH_HANDS are symmetric about the sagittal plane.
  const glm::vec3 lh = b.relative(f, B::leftHand, B::chest), rh = b.relative(f, B::rightHand, B::chest);
  CHECK(std::abs(lh.x + rh.x) < 0.02f);
  CHECK(std::abs(lh.y - rh.y) < 0.02f);
}

TEST_CASE("aGestureSoonAfterAnotherGoesStraightThereWithoutRetracting") {
  const Sampled s = realizeDefault(bml(R"(<gesture id="g1" lexeme="CONDUIT" mode="RIGHT_HAND" start="0.2"/>
                                          <gesture id="g2" lexeme="STOP" mode="RIGHT_HAND" start="g1:end-0.2"/>)"));
  const double relax1 = s.sync("g1", "relax"), start2 = s.sync("g2", "start");
  REQUIRE(start2 > relax1);
  // Between g1's relax and g2's start the hand stays up instead of sinking back to rest.
  const glm::vec3 rest = s.relative(0, B::rightHand, B::chest);
  for (size_t f = s.frameAt(relax1); f <= s.frameAt(start2); ++f)
    CHECK(glm::length(s.relative(f, B::rightHand, B::chest) - rest) > 0.15f);
}

TEST_CASE("aNodWithRepetitionNMakesNDownStrokesAndAShakeTwoNExcursions") {
  for (int n : {1, 2, 3}) {
    CAPTURE(n);
    realizer::RealizeOptions o;
    o.idle = false;
    const std::string r = std::to_string(n);
    const Sampled nod = realizeDefault(bml("<head id=\"h1\" lexeme=\"NOD\" repetition=\"" + r + "\" amount=\"0.8\" start=\"0.3\"/>"), o);
    const Sampled shake = realizeDefault(bml("<head id=\"h1\" lexeme=\"SHAKE\" repetition=\"" + r + "\" amount=\"0.8\" start=\"0.3\"/>"), o);
    std::vector<float> pitch, yaw_left, yaw_right;
    for (size_t f = 0; f < nod.frames(); ++f) {
      const glm::vec3 fwd = nod.rot(f, B::head) * glm::vec3(0, 0, 1);
      pitch.push_back(-fwd.y);  // + looking down
    }
    for (size_t f = 0; f < shake.frames(); ++f) {
      const glm::vec3 fwd = shake.rot(f, B::head) * glm::vec3(0, 0, 1);
      yaw_left.push_back(fwd.x);
      yaw_right.push_back(-fwd.x);
    }
    CHECK(countPeaks(pitch, 0.03f) == n);
    CHECK(countPeaks(yaw_left, 0.03f) + countPeaks(yaw_right, 0.03f) == 2 * n);
  }
}

TEST_CASE("gazeLandsOnItsTargetWithBothEyesConvergingBetweenReadyAndRelax") {
  for (const char* influence : {"EYES", "NECK", "SHOULDER", "WAIST", "WHOLE"}) {
    CAPTURE(influence);
    const std::string target = std::string(influence) == "EYES" ? "camera" : "left";
    const Sampled s = realizeDefault(bml(std::string("<gaze id=\"z1\" target=\"") + target + "\" influence=\"" + influence +
                                         "\" start=\"0.3\" ready=\"1.0\" relax=\"2.5\" end=\"3.0\"/>"));
    const glm::vec3 t = target == "camera" ? glm::vec3(0, 1.6f, 2.0f) : glm::vec3(1.5f, 1.5f, 1.5f);
    double sum = 0;
    float worst = 0;
    int n = 0;
    for (size_t f = s.frameAt(1.0); f <= s.frameAt(2.5); ++f) {
      for (B eye : {B::leftEye, B::rightEye}) {
        const float e = angleBetweenDeg(s.rot(f, eye) * glm::vec3(0, 0, 1), t - s.pos(f, eye));
        sum += e, ++n, worst = std::max(worst, e);
      }
    }
    CHECK(sum / n < 1.0);
    CHECK(worst < 2.0f);
  }
}

TEST_CASE("gazeInfluenceDecidesHowMuchOfTheBodyTurns") {
  auto chestTurn = [](const char* influence) {
    const Sampled s = realizeDefault(bml(std::string("<gaze id=\"z1\" target=\"left\" influence=\"") + influence +
                                         "\" start=\"0.3\" ready=\"1.0\" relax=\"2.5\" end=\"3.0\"/>"));
    return angleDeg(s.rot(s.frameAt(2.0), B::upperChest) * glm::conjugate(s.rot(0, B::upperChest)));
  };
  CHECK(chestTurn("NECK") < 3.0f);
  CHECK(chestTurn("WAIST") > chestTurn("NECK") + 5.0f);
}

TEST_CASE("pointingAimsTheIndexFingerAtTheTarget") {
  for (const char* target : {"bluebox", "redbox", "left", "right"}) {
    CAPTURE(target);
    const Sampled s = realizeDefault(bml(std::string("<pointing id=\"p1\" target=\"") + target + "\" start=\"0.3\"/>"));
    const auto scene = scheduler::defaultScene().targets.at(target);
    const glm::vec3 t(static_cast<float>(scene[0]), static_cast<float>(scene[1]), static_cast<float>(scene[2]));
    const bool left = t.x > 0.2f;
    const B hand = left ? B::leftHand : B::rightHand, tip = left ? B::leftIndexDistal : B::rightIndexDistal;
    const size_t f = s.frameAt(0.5 * (s.sync("p1", "ready") + s.sync("p1", "relax")));
    CHECK(angleBetweenDeg(s.pos(f, tip) - s.pos(f, hand), t - s.pos(f, tip)) < 15.0f);
  }
}

TEST_CASE("pointingBehindTurnsTheTorso") {
  scheduler::Scene scene = scheduler::defaultScene();
  scene.targets["behind"] = {-0.8, 1.2, -1.5};
  const Sampled front = realizeDefault(bml(R"(<pointing id="p1" target="redbox" start="0.3"/>)"), {}, &scene);
  const Sampled back = realizeDefault(bml(R"(<pointing id="p1" target="behind" start="0.3"/>)"), {}, &scene);
  auto turn = [](const Sampled& s) {
    const size_t f = s.frameAt(0.5 * (s.sync("p1", "ready") + s.sync("p1", "relax")));
    return angleDeg(s.rot(f, B::upperChest) * glm::conjugate(s.rot(0, B::upperChest)));
  };
  CHECK(turn(front) < 5.0f);
  CHECK(turn(back) > 20.0f);
}

TEST_CASE("aWalkArrivesAtItsTargetFacingTheWayItWent") {
  realizer::RealizeOptions o;
  o.idle = false;
  const Sampled s = realizeDefault(bml(R"(<locomotion id="l1" target="left" start="0.2" end="3.2"/>)"), o);
  const size_t end = std::min(s.frameAt(3.6), s.frames() - 1);
  const glm::vec3 hips = s.pos(end, B::hips) - s.pos(0, B::hips);
  CHECK(std::abs(hips.x - 1.5f) < 0.05f);
  CHECK(std::abs(hips.z - 1.5f) < 0.05f);
  const glm::vec3 fwd = s.rot(end, B::hips) * glm::vec3(0, 0, 1);
  CHECK(angleBetweenDeg(glm::vec3(fwd.x, 0, fwd.z), glm::vec3(1, 0, 1)) < 5.0f);
  // The feet lift in turn.
  float left_up = 0, right_up = 0;
  for (size_t f = s.frameAt(0.8); f < s.frameAt(2.6); ++f) {
    left_up = std::max(left_up, s.pos(f, B::leftFoot).y - s.pos(0, B::leftFoot).y);
    right_up = std::max(right_up, s.pos(f, B::rightFoot).y - s.pos(0, B::rightFoot).y);
  }
  CHECK(left_up > 0.03f);
  CHECK(right_up > 0.03f);
}

TEST_CASE("sittingLowersTheHipsAndBendsTheKnees") {
  const Sampled s = realizeDefault(bml(R"(<posture id="po1" start="0.2" ready="1.2" relax="3.0" end="4.0"><stance type="SITTING"/></posture>)"));
  const size_t f = s.frameAt(2.0);
  CHECK(s.pos(f, B::hips).y < s.pos(0, B::hips).y - 0.25f);
  CHECK(angleDeg(s.local[f][static_cast<size_t>(B::leftLowerLeg)]) > 60.0f);
  const size_t back = s.frames() - 1;
  CHECK(std::abs(s.pos(back, B::hips).y - s.pos(0, B::hips).y) < 0.03f);
}

TEST_CASE("anInterruptedGestureRetractsSmoothlyFromWhereItWas") {
  realizer::Session session;
  session.submit(bml(R"(<gesture id="g1" lexeme="WAVE" start="0.2" end="3.0"/>)", "bml1"), "a.bml", ".", 0.0);
  session.submit("<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml2\" composition=\"REPLACE\">"
                 "<head id=\"h1\" lexeme=\"NOD\" start=\"0.1\"/></bml>", "b.bml", ".", 1.2);
  markup::Diagnostics d;
  const realizer::Realized r = realizer::realize(session.plans(), character::defaultCharacter(), {}, d);
  const character::Rig rig = character::buildRig(character::defaultCharacter());
  // The right hand's local rotations: no jump at the interruption, and back at rest afterwards.
  const auto& a = r.animation;
  const int k = r.humanoid_joints[static_cast<size_t>(B::rightLowerArm)];
  REQUIRE(k >= 0);
  auto at = [&](size_t f) { return a.rotations[f * a.joints.size() + static_cast<size_t>(k)]; };
  float worst = 0;
  for (size_t f = 1; f < a.frames; ++f) worst = std::max(worst, angleDeg(at(f) * glm::conjugate(at(f - 1))));
  CHECK(worst < 20.0f);
  const size_t cut = static_cast<size_t>(1.2 * a.fps);
  CHECK(angleDeg(at(cut) * glm::conjugate(at(0))) > 30.0f);            // it was mid-wave
  CHECK(angleDeg(at(a.frames - 1) * glm::conjugate(at(0))) < 2.0f);     // and came back
}

TEST_CASE("robotExpressiveMovesItsArmsHeadAndLegs") {
  auto ch = character::loadCharacter(std::string(ANIMA_TEST_DATA) + "/assets/RobotExpressive.glb");
  REQUIRE(ch);
  const Sampled s = realizeOn(ch.value(), bml(R"(<gesture id="g1" lexeme="WAVE" start="0.2"/>
                                                 <head id="h1" lexeme="NOD" start="0.5"/>
                                                 <locomotion id="l1" target="left" start="2.5" end="5.0"/>)"));
  auto moved = [&](B b) {
    float m = 0;
    for (size_t f = 0; f < s.frames(); ++f) m = std::max(m, angleDeg(s.local[f][static_cast<size_t>(b)] * glm::conjugate(s.local[0][static_cast<size_t>(b)])));
    return m;
  };
  CHECK(moved(B::rightUpperArm) > 20.0f);
  CHECK(moved(B::head) > 3.0f);
  CHECK(moved(B::leftUpperLeg) > 10.0f);
  // Its arms rest down, not in its bind pose.
  CHECK(s.pos(0, B::rightLowerArm).y < s.pos(0, B::rightUpperArm).y - 0.05f * s.rig.height_m);
}

}  // TEST_SUITE

TEST_SUITE("realizer") {

TEST_CASE("posturePosePartsAndStancesChangeTheRestPoseAndComeBack") {
  const Sampled s = realizeDefault(bml(R"(<posture id="p1" start="0.2" ready="1.2" relax="2.2" end="3.2"><stance type="STANDING"/><pose part="ARMS" lexeme="ARMS_CROSSED"/></posture>
      <posture id="p2" start="3.4" ready="4.4" relax="5.0" end="6.0"><stance type="CROUCHING"/></posture>
      <posture id="p3" start="6.2" ready="7.4" relax="8.0" end="9.2"><stance type="LYING"/></posture>)"));
  CHECK(s.diagnostics.size() == 0);
  // Arms crossed: both hands in front of the torso, near the middle.
  const size_t crossed = s.frameAt(1.8);
  for (B hand : {B::leftHand, B::rightHand}) {
    const glm::vec3 h = s.relative(crossed, hand, B::chest), rest = s.relative(0, hand, B::chest);
    CHECK(h.z > 0.03f);               // in front of the spine
    CHECK(h.y > rest.y + 0.15f);      // raised to the belly
    CHECK(std::abs(h.x) < 0.15f);     // near the middle, where at rest they hang at the sides
    CHECK(std::abs(rest.x) > 0.2f);
  }
  // Crouching: the hips come well down.
  CHECK(s.pos(s.frameAt(4.7), B::hips).y < s.pos(0, B::hips).y - 0.3f);
  // Lying: the trunk is horizontal.
  const glm::vec3 up = s.rot(s.frameAt(7.7), B::spine) * glm::vec3(0, 1, 0);
  CHECK(std::abs(up.y) < 0.2f);
  // And back to standing with the arms at rest at the end.
  const size_t last = s.frames() - 1;
  CHECK(std::abs(s.pos(last, B::hips).y - s.pos(0, B::hips).y) < 0.03f);
  CHECK(glm::length(s.relative(last, B::rightHand, B::chest) - s.relative(0, B::rightHand, B::chest)) < 0.03f);
}

TEST_CASE("aPostureShiftStaysAndAGestureReturnsToItsArms") {
  const Sampled s = realizeDefault(bml(R"(<postureShift id="p1" start="0.2" end="1.2"><stance type="STANDING"/><pose part="ARMS" lexeme="ARMS_AKIMBO"/></postureShift>
      <gesture id="g1" lexeme="BEAT" mode="RIGHT_HAND" start="2.0"/>)"));
  const glm::vec3 akimbo = s.relative(s.frameAt(1.8), B::rightHand, B::chest);
  CHECK(glm::length(akimbo - s.relative(0, B::rightHand, B::chest)) > 0.1f);
  const size_t last = s.frames() - 1;
  CHECK(glm::length(s.relative(last, B::rightHand, B::chest) - akimbo) < 0.03f);
}

}  // TEST_SUITE

TEST_SUITE("realizer") {

TEST_CASE("aFractionalRepetitionIsRealizedInPartWithAWarningNotDropped") {
  realizer::RealizeOptions o;
  o.idle = false;
  realizer::Session session;
  session.submit(bml(R"(<head id="h1" lexeme="NOD" repetition="0.5" amount="0.8" start="0.2"/>)"), "t.bml", ".", 0.0);
  const auto result = session.finish();
  REQUIRE(result.plans.size() == 1);
  CHECK(result.plans[0].behaviors.size() == 1);
  int fractional = 0;
  for (const auto& i : result.issues) fractional += i.diagnostic.code == "FRACTIONAL_REPETITION" ? 1 : 0;
  CHECK(fractional == 1);
  CHECK_FALSE(result.hasErrors());
  const Sampled half = realizeDefault(bml(R"(<head id="h1" lexeme="SHAKE" repetition="1.5" amount="0.8" start="0.3"/>)"), o);
  std::vector<float> left, right;
  for (size_t f = 0; f < half.frames(); ++f) {
    const glm::vec3 fwd = half.rot(f, B::head) * glm::vec3(0, 0, 1);
    left.push_back(fwd.x);
    right.push_back(-fwd.x);
  }
  CHECK(countPeaks(left, 0.03f) + countPeaks(right, 0.03f) == 3);  // one and a half shakes
}

}  // TEST_SUITE

TEST_SUITE("realizer") {

TEST_CASE("aGazeWithOnlyAnOffsetLooksAlongItInsteadOfBeingDropped") {
  const Sampled s = realizeDefault(bml(R"(<gaze id="z1" offsetAngle="25" offsetDirection="RIGHT" start="0.3" ready="0.8" relax="2.0" end="2.4"/>)"));
  REQUIRE(s.realized.realized == 1);
  int notes = 0;
  const size_t f = s.frameAt(1.5);
  // The eyes look to the character's right (-x) by about the offset.
  const glm::vec3 eye = s.rot(f, B::rightEye) * glm::vec3(0, 0, 1);
  const float yaw = std::atan2(eye.x, eye.z) * 57.2957795f;
  CHECK(yaw < -15.0f);
  CHECK(yaw > -35.0f);
  realizer::Session session;
  session.submit(bml(R"(<gaze id="z1" offsetAngle="25" offsetDirection="RIGHT" start="0.3"/>)"), "t.bml", ".", 0.0);
  for (const auto& i : session.finish().issues) notes += i.diagnostic.code == "GAZE_WITHOUT_TARGET" ? 1 : 0;
  CHECK(notes == 1);
}

}  // TEST_SUITE
