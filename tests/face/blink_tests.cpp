// Blink planning, blink shape and lids following eye pitch.
#include <doctest/doctest.h>

#include <vector>

#include "face/blinks.h"

using namespace anima::face;

TEST_SUITE("face") {

TEST_CASE("blinkRateOverTenMinutesIsConversational") {
  for (std::uint64_t seed : {1ull, 2ull, 42ull, 12345ull}) {
    std::vector<double> starts;
    planBlinks(600.0, seed, {}, starts);
    const double per_min = static_cast<double>(starts.size()) / 10.0;
    CAPTURE(seed);
    CHECK(per_min >= 20.0);
    CHECK(per_min <= 32.0);
    for (std::size_t i = 1; i < starts.size(); ++i) CHECK(starts[i] - starts[i - 1] >= 0.4 - 1e-9);
    CHECK(starts.front() >= 0.0);
    CHECK(starts.back() < 600.0);
  }
}

TEST_CASE("theSameSeedGivesTheSameBlinksAndAnotherSeedOthers") {
  std::vector<double> a, b, c;
  const double gaze[] = {3.0, 7.5, 12.0};
  planBlinks(60.0, 7, gaze, a);
  planBlinks(60.0, 7, gaze, b);
  planBlinks(60.0, 8, gaze, c);
  CHECK(a == b);
  CHECK(a != c);
}

TEST_CASE("gazeShiftsEvokeBlinksAtTheirOnset") {
  std::vector<double> gaze;
  for (double t = 1.0; t < 300.0; t += 3.0) gaze.push_back(t);
  std::vector<double> starts;
  planBlinks(300.0, 3, gaze, starts);
  int evoked = 0;
  for (double g : gaze)
    for (double s : starts)
      if (s == g) ++evoked;
  // Probability 0.5 per shift, less the shifts that fall in a refractory period.
  CHECK(evoked > static_cast<int>(gaze.size()) / 4);
  CHECK(evoked < static_cast<int>(gaze.size()) * 3 / 4);
  std::vector<double> none;
  planBlinks(300.0, 3, {}, none);
  int coincident = 0;
  for (double g : gaze)
    for (double s : none)
      if (s == g) ++coincident;
  CHECK(coincident == 0);
}

TEST_CASE("aBlinkClosesFasterThanItOpens") {
  const double starts[] = {1.0};
  double closed_at = -1.0, open_at = -1.0;
  for (double t = 1.0; t < 1.5; t += 0.001) {
    const float w = blinkWeight01(starts, t);
    if (closed_at < 0.0 && w >= 0.95f) closed_at = t;
    if (closed_at >= 0.0 && open_at < 0.0 && w <= 0.05f) open_at = t;
  }
  REQUIRE(closed_at > 0.0);
  REQUIRE(open_at > 0.0);
  const double close_s = closed_at - 1.0;
  const double open_s = open_at - closed_at;
  CHECK(close_s < 0.08);
  CHECK(open_s > 0.13);
  CHECK(close_s < open_s);
  CHECK(blinkWeight01(starts, 0.99) == 0.0f);
  CHECK(blinkWeight01(starts, 1.0 + kBlinkDuration_s) == 0.0f);
}

TEST_CASE("lookingDownLowersTheLidsAndLookingUpRaisesThem") {
  FaceWeights down, up, level;
  eyelidsFollowPitch(0.4f, down);
  eyelidsFollowPitch(-0.4f, up);
  eyelidsFollowPitch(0.0f, level);
  CHECK(down[Arkit::eyeBlinkLeft] > 0.1f);
  CHECK(down[Arkit::eyeBlinkRight] == down[Arkit::eyeBlinkLeft]);
  CHECK(down[Arkit::eyeLookDownLeft] > 0.5f);
  CHECK(down[Arkit::eyeWideLeft] == 0.0f);
  CHECK(up[Arkit::eyeWideLeft] > 0.1f);
  CHECK(up[Arkit::eyeLookUpRight] > 0.5f);
  CHECK(up[Arkit::eyeBlinkLeft] == 0.0f);
  CHECK(level[Arkit::eyeBlinkLeft] == 0.0f);
  CHECK(level[Arkit::eyeWideLeft] == 0.0f);
}

}  // TEST_SUITE
