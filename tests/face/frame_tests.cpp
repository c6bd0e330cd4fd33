// FaceFrameJob: amounts, same-AU resolution, speech over expressions, blinks, validation.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "face/blinks.h"
#include "face/face_frame.h"

using namespace anima::face;

namespace {

FaceProgram lexeme(const char* name, FaceTimes times, float amount, std::uint16_t order = 0, bool persistent = false) {
  const Expression* e = findExpression(name);
  REQUIRE(e);
  FaceProgram p;
  REQUIRE(makeFaceProgram(*e, times, amount, persistent, order, p));
  return p;
}

FaceProgram facs(std::uint8_t au, float intensity, FaceTimes times, float amount, std::uint16_t order = 0) {
  FaceProgram p;
  p.times = times;
  p.amount01 = amount;
  p.order = order;
  p.aus[0] = {au, Side::Both, intensity};
  p.au_count = 1;
  return p;
}

FaceWeights frame(std::span<const FaceProgram> programs, double t, std::span<const VisemeKey> visemes = {},
                  std::span<const double> blinks = {}, float pitch = 0.0f) {
  FaceWeights w;
  FaceFrameJob job{programs, visemes, nullptr, blinks, t, pitch, &w};
  REQUIRE(job.run());
  return w;
}

constexpr FaceTimes kLong{0.0, 0.3, 5.0, 5.5};

}  // namespace

TEST_SUITE("face") {

TEST_CASE("raiseBrowsAt03IsClearlyBelowRaiseBrowsAt1OnBrowInnerUp") {
  const FaceProgram weak[] = {lexeme("RAISE_BROWS", kLong, 0.3f)};
  const FaceProgram full[] = {lexeme("RAISE_BROWS", kLong, 1.0f)};
  const float w03 = frame(weak, 1.0)[Arkit::browInnerUp];
  const float w10 = frame(full, 1.0)[Arkit::browInnerUp];
  CHECK(w03 == doctest::Approx(0.3f));
  CHECK(w10 == doctest::Approx(1.0f));
  CHECK(w03 < 0.5f * w10);
}

TEST_CASE("everyExpressionGrowsMonotonicallyWithAmount") {
  for (const Expression& e : expressions()) {
    if (e.aus.empty()) continue;
    CAPTURE(std::string(e.name));
    FaceWeights prev{};
    float prev_total = 0.0f;
    for (float amount = 0.1f; amount <= 1.0001f; amount += 0.1f) {
      FaceProgram p;
      REQUIRE(makeFaceProgram(e, kLong, std::min(amount, 1.0f), false, 0, p));
      const FaceWeights w = frame({&p, 1}, 1.0);
      float total = 0.0f;
      for (std::size_t c = 0; c < kArkitCount; ++c) {
        CHECK(w.arkit[c] >= prev.arkit[c] - 1e-6f);
        total += w.arkit[c];
      }
      CHECK(total > prev_total);
      prev = w;
      prev_total = total;
    }
  }
}

TEST_CASE("theLaterStartingProgramWinsASharedAuWhileItIsActive") {
  const FaceProgram programs[] = {facs(12, 1.0f, {0.0, 0.2, 10.0, 10.5}, 1.0f),
                                  facs(12, 1.0f, {2.0, 2.2, 5.0, 5.3}, 0.2f)};
  CHECK(frame(programs, 1.0)[Arkit::mouthSmileLeft] == doctest::Approx(1.0f));
  CHECK(frame(programs, 3.5)[Arkit::mouthSmileLeft] == doctest::Approx(0.2f));
  CHECK(frame(programs, 7.0)[Arkit::mouthSmileLeft] == doctest::Approx(1.0f));
  // The hand-over is continuous.
  float prev = frame(programs, 1.9)[Arkit::mouthSmileLeft];
  for (double t = 1.9; t < 5.6; t += 1.0 / 30.0) {
    const float w = frame(programs, t)[Arkit::mouthSmileLeft];
    CHECK(std::fabs(w - prev) <= 0.35f);
    prev = w;
  }
}

TEST_CASE("sameStartTiesGoToTheHigherOrder") {
  const FaceProgram programs[] = {facs(4, 1.0f, kLong, 1.0f, 1), facs(4, 1.0f, kLong, 0.25f, 2)};
  CHECK(frame(programs, 1.0)[Arkit::browDownLeft] == doctest::Approx(0.25f));
}

TEST_CASE("differentAusAddOnASharedChannelAndClampAtOne") {
  const FaceProgram six[] = {facs(6, 1.0f, kLong, 1.0f)};
  const FaceProgram seven[] = {facs(7, 0.5f, kLong, 1.0f)};
  const FaceProgram both[] = {facs(6, 1.0f, kLong, 1.0f), facs(7, 0.5f, kLong, 1.0f, 1)};
  const float s6 = frame(six, 1.0)[Arkit::eyeSquintLeft];
  const float s7 = frame(seven, 1.0)[Arkit::eyeSquintLeft];
  CHECK(frame(both, 1.0)[Arkit::eyeSquintLeft] == doctest::Approx(s6 + s7));
  const FaceProgram many[] = {facs(7, 1.0f, kLong, 1.0f), facs(44, 1.0f, kLong, 1.0f, 1),
                              facs(6, 1.0f, kLong, 1.0f, 2)};
  CHECK(frame(many, 1.0)[Arkit::eyeSquintLeft] == 1.0f);
}

TEST_CASE("aFaceShiftHoldsAfterItsEnd") {
  const FaceProgram shift[] = {lexeme("JOY", {1.0, 1.5, 1.5, 1.5}, 1.0f, 0, true)};
  CHECK(frame(shift, 0.5)[Arkit::mouthSmileLeft] == 0.0f);
  CHECK(frame(shift, 60.0)[Arkit::mouthSmileLeft] > 0.7f);
}

TEST_CASE("aLaterFaceShiftReplacesTheWholeEarlierOne") {
  const FaceProgram sad[] = {lexeme("JOY", {0.0, 0.5, 0.5, 0.5}, 1.0f, 0, true),
                             lexeme("SAD", {2.0, 2.5, 2.5, 2.5}, 1.0f, 1, true)};
  CHECK(frame(sad, 1.0)[Arkit::mouthSmileLeft] > 0.7f);
  const FaceWeights later = frame(sad, 5.0);
  CHECK(later[Arkit::mouthSmileLeft] == 0.0f);  // AU12 is not in SAD, and still goes
  CHECK(later[Arkit::browInnerUp] > 0.5f);
  const FaceProgram neutral[] = {lexeme("JOY", {0.0, 0.5, 0.5, 0.5}, 1.0f, 0, true),
                                 lexeme("NEUTRAL", {2.0, 2.5, 2.5, 2.5}, 1.0f, 1, true)};
  CHECK(frame(neutral, 2.25)[Arkit::mouthSmileLeft] > 0.2f);
  for (float v : frame(neutral, 5.0).arkit) CHECK(v == 0.0f);
  // A temporary faceLexeme does not end a faceShift.
  const FaceProgram over[] = {lexeme("JOY", {0.0, 0.5, 0.5, 0.5}, 1.0f, 0, true),
                              lexeme("RAISE_BROWS", {2.0, 2.2, 3.0, 3.2}, 1.0f, 1)};
  CHECK(frame(over, 5.0)[Arkit::mouthSmileLeft] > 0.7f);
}

TEST_CASE("aSmileWhileTalkingStillOpensTheMouth") {
  const FaceProgram smile[] = {lexeme("RAISE_MOUTH_CORNERS", {0.0, 0.2, 4.0, 4.5}, 1.0f)};
  const double starts[] = {1.0, 1.4};
  std::vector<VisemeKey> keys;
  visemesFromText("ha ha", starts, 1.8, keys);
  float jaw_max = 0.0f, smile_min = 1.0f;
  for (double t = 1.0; t < 1.8; t += 0.01) {
    const FaceWeights w = frame(smile, t, keys);
    jaw_max = std::max(jaw_max, w[Arkit::jawOpen]);
    smile_min = std::min(smile_min, w[Arkit::mouthSmileLeft]);
  }
  CHECK(jaw_max > 0.4f);
  CHECK(smile_min > 0.5f);
  CHECK(frame(smile, 3.0, keys)[Arkit::mouthSmileLeft] == doctest::Approx(1.0f));
  // An expression's jaw gives way to speech while talking and comes back after.
  const FaceProgram open[] = {lexeme("OPEN_MOUTH", {0.0, 0.2, 4.0, 4.5}, 1.0f)};
  const VisemeKey pp[] = {{1.0, 1.1, Viseme::PP}};
  CHECK(frame(open, 1.05, pp)[Arkit::jawOpen] < 0.15f);
  CHECK(frame(open, 3.0, pp)[Arkit::jawOpen] > 0.5f);
}

TEST_CASE("aBlinkClosesTheLidsOverAnExpressionAndCancelsWideEyes") {
  const FaceProgram wide[] = {lexeme("WIDEN_EYES", kLong, 1.0f)};
  const double blinks[] = {1.0};
  const FaceWeights closed = frame(wide, 1.0 + kBlinkClose_s + 0.01, {}, blinks);
  CHECK(closed[Arkit::eyeBlinkLeft] == doctest::Approx(1.0f));
  CHECK(closed[Arkit::eyeBlinkRight] == doctest::Approx(1.0f));
  CHECK(closed[Arkit::eyeWideLeft] < 0.01f);
  CHECK(frame(wide, 2.0, {}, blinks)[Arkit::eyeWideLeft] == doctest::Approx(1.0f));
  const FaceWeights down = frame({}, 2.0, {}, {}, 0.5f);
  CHECK(down[Arkit::eyeBlinkLeft] > 0.1f);
}

TEST_CASE("aFapProgramMovesItsChannel") {
  FaceProgram p;
  p.times = kLong;
  p.amount01 = 1.0f;
  p.fap = 3;
  p.fap_value = 512.0;
  CHECK(frame({&p, 1}, 1.0)[Arkit::jawOpen] == doctest::Approx(0.5f));
}

TEST_CASE("headAusInAProgramAreIgnored") {
  const FaceProgram head[] = {facs(53, 1.0f, kLong, 1.0f)};
  const FaceWeights w = frame(head, 1.0);
  for (float v : w.arkit) CHECK(v == 0.0f);
}

TEST_CASE("faceFrameValidateRejectsEachBadInput") {
  FaceWeights w;
  const FaceProgram good[] = {facs(12, 1.0f, kLong, 0.5f)};
  CHECK(FaceFrameJob{good, {}, nullptr, {}, 1.0, 0.0f, &w}.validate());
  CHECK_FALSE(FaceFrameJob{good, {}, nullptr, {}, 1.0, 0.0f, nullptr}.validate());
  CHECK_FALSE(FaceFrameJob{good, {}, nullptr, {}, std::nan(""), 0.0f, &w}.validate());
  CHECK_FALSE(FaceFrameJob{good, {}, nullptr, {}, 1.0, std::nanf(""), &w}.validate());
  const FaceProgram unsorted[] = {facs(12, 1.0f, {2.0, 2.1, 3.0, 3.1}, 0.5f), facs(4, 1.0f, kLong, 0.5f)};
  CHECK_FALSE(FaceFrameJob{unsorted, {}, nullptr, {}, 1.0, 0.0f, &w}.validate());
  FaceProgram too_many = good[0];
  too_many.au_count = 13;
  CHECK_FALSE(FaceFrameJob{{&too_many, 1}, {}, nullptr, {}, 1.0, 0.0f, &w}.validate());
  const FaceProgram loud[] = {facs(12, 1.0f, kLong, 1.5f)};
  CHECK_FALSE(FaceFrameJob{loud, {}, nullptr, {}, 1.0, 0.0f, &w}.validate());
  const FaceProgram backwards[] = {facs(12, 1.0f, {1.0, 0.5, 2.0, 3.0}, 0.5f)};
  CHECK_FALSE(FaceFrameJob{backwards, {}, nullptr, {}, 1.0, 0.0f, &w}.validate());
  const FaceProgram unknown_au[] = {facs(3, 1.0f, kLong, 0.5f)};
  CHECK_FALSE(FaceFrameJob{unknown_au, {}, nullptr, {}, 1.0, 0.0f, &w}.validate());
  const FaceProgram strong_au[] = {facs(12, 1.5f, kLong, 0.5f)};
  CHECK_FALSE(FaceFrameJob{strong_au, {}, nullptr, {}, 1.0, 0.0f, &w}.validate());
  FaceProgram bad_fap = good[0];
  bad_fap.fap = 69;
  CHECK_FALSE(FaceFrameJob{{&bad_fap, 1}, {}, nullptr, {}, 1.0, 0.0f, &w}.validate());
  const VisemeKey keys[] = {{0.0, 0.1, Viseme::aa}};
  std::size_t cursor = 5;
  CHECK_FALSE(FaceFrameJob{good, keys, &cursor, {}, 1.0, 0.0f, &w}.validate());
  CHECK_FALSE(FaceFrameJob{good, keys, &cursor, {}, 1.0, 0.0f, &w}.run());
}

}  // TEST_SUITE
