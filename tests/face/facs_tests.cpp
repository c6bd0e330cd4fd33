// FACS AU table, intensity letters and MPEG-4 FAPs.
#include <doctest/doctest.h>

#include <numeric>

#include "face/facs.h"
#include "face/fap.h"

using namespace anima::face;

namespace {

float total(const FaceWeights& w) { return std::accumulate(w.arkit.begin(), w.arkit.end(), 0.0f); }

}  // namespace

TEST_SUITE("face") {

TEST_CASE("everyClaimedAuMovesAtLeastOneShape") {
  // The AUs the brief requires, then every AU the table has rows for.
  for (int au : {1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 16, 17, 18, 20, 22, 23, 24, 25, 26, 27, 28, 41, 43, 45, 46,
                 61, 62, 63, 64}) {
    CAPTURE(au);
    CHECK(isClaimedAu(au));
  }
  for (int au = 0; au <= 70; ++au) {
    if (!isClaimedAu(au)) continue;
    CAPTURE(au);
    FaceWeights w;
    REQUIRE(addAu({static_cast<std::uint8_t>(au), Side::Both, 1.0f}, 1.0f, w));
    CHECK(total(w) > 0.0f);
  }
  for (const AuShape& row : auTable()) CHECK(row.weight01 > 0.0f);
}

TEST_CASE("headAusAreNotFaceChannelsAndLeaveTheFaceUntouched") {
  for (int au = 51; au <= 58; ++au) {
    FaceWeights w;
    CHECK(isHeadAu(au));
    CHECK_FALSE(addAu({static_cast<std::uint8_t>(au), Side::Both, 1.0f}, 1.0f, w));
    CHECK(total(w) == 0.0f);
  }
  FaceWeights w;
  CHECK_FALSE(addAu({3, Side::Both, 1.0f}, 1.0f, w));
}

TEST_CASE("au4RaisesBrowDownOnBothSides") {
  FaceWeights w;
  addAu({4, Side::Both, 1.0f}, 1.0f, w);
  CHECK(w[Arkit::browDownLeft] > 0.9f);
  CHECK(w[Arkit::browDownRight] > 0.9f);
  CHECK(w[Arkit::browInnerUp] == 0.0f);
}

TEST_CASE("aLeftAuMovesOnlyTheLeftSideAndHalfTheCentre") {
  FaceWeights smile;
  addAu({12, Side::Left, 1.0f}, 1.0f, smile);
  CHECK(smile[Arkit::mouthSmileLeft] > 0.9f);
  CHECK(smile[Arkit::mouthSmileRight] == 0.0f);
  FaceWeights brow;
  addAu({1, Side::Right, 1.0f}, 1.0f, brow);
  CHECK(brow[Arkit::browInnerUp] == doctest::Approx(0.5f));
  FaceWeights wink;
  addAu({46, Side::Both, 1.0f}, 1.0f, wink);
  CHECK(wink[Arkit::eyeBlinkLeft] > 0.9f);
  CHECK(wink[Arkit::eyeBlinkRight] == 0.0f);
}

TEST_CASE("auWeightIsLinearInIntensityAndWeight") {
  FaceWeights a, b;
  addAu({12, Side::Both, 0.6f}, 0.5f, a);
  addAu({12, Side::Both, 1.0f}, 1.0f, b);
  CHECK(a[Arkit::mouthSmileLeft] == doctest::Approx(0.3f * b[Arkit::mouthSmileLeft]));
}

TEST_CASE("facsIntensityLettersRiseFromTraceToMaximum") {
  const char letters[] = {'A', 'B', 'C', 'D', 'E'};
  float prev = 0.0f;
  for (char c : letters) {
    auto v = intensityFromLetter(c);
    REQUIRE(v);
    CHECK(*v > prev);
    prev = *v;
  }
  CHECK(*intensityFromLetter('A') == doctest::Approx(0.15f));
  CHECK(*intensityFromLetter('e') == doctest::Approx(1.0f));
  CHECK_FALSE(intensityFromLetter('F'));
  CHECK_FALSE(intensityFromLetter('0'));
}

TEST_CASE("fapsMoveTheChannelOfTheirDirectionNormalisedByFullScale") {
  FaceWeights jaw;
  CHECK(addFap(3, 512.0, 1.0f, jaw));
  CHECK(jaw[Arkit::jawOpen] == doctest::Approx(0.5f));
  FaceWeights full;
  addFap(3, 5000.0, 1.0f, full);
  CHECK(full[Arkit::jawOpen] == doctest::Approx(1.0f));
  FaceWeights up, down;
  addFap(12, 256.0, 1.0f, up);
  addFap(12, -256.0, 1.0f, down);
  CHECK(up[Arkit::mouthSmileLeft] > 0.4f);
  CHECK(up[Arkit::mouthFrownLeft] == 0.0f);
  CHECK(down[Arkit::mouthFrownLeft] > 0.4f);
  FaceWeights lid;
  addFap(19, 1024.0, 0.5f, lid);
  CHECK(lid[Arkit::eyeBlinkLeft] == doctest::Approx(0.5f));
  CHECK(lid[Arkit::eyeBlinkRight] == 0.0f);
  FaceWeights brow;
  addFap(31, 512.0, 1.0f, brow);
  addFap(32, 512.0, 1.0f, brow);
  CHECK(brow[Arkit::browInnerUp] == doctest::Approx(1.0f));
}

TEST_CASE("fapsThatAreNotFaceShapesAreRefused") {
  for (int fap : {0, 1, 2, 48, 49, 50, 65, 68, 69}) {
    FaceWeights w;
    CAPTURE(fap);
    CHECK_FALSE(addFap(fap, 100.0, 1.0f, w));
    CHECK(total(w) == 0.0f);
  }
}

}  // TEST_SUITE
