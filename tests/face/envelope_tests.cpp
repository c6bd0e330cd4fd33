// Face envelopes over start / attackPeak / relax / end.
#include <doctest/doctest.h>

#include <cmath>
#include <initializer_list>

#include "face/envelope.h"

using namespace anima::face;

TEST_SUITE("face") {

TEST_CASE("envelopeIsAtItsPeakByAttackPeakAndZeroFromEnd") {
  const FaceTimes t{1.0, 1.3, 2.0, 2.4};
  CHECK(envelope01(t, 0.99) == 0.0f);
  CHECK(envelope01(t, 1.0) == 0.0f);
  CHECK(envelope01(t, 1.15) == doctest::Approx(0.5f));
  CHECK(envelope01(t, 1.3) == doctest::Approx(1.0f));
  CHECK(envelope01(t, 1.7) == 1.0f);
  CHECK(envelope01(t, 2.0) == 1.0f);
  CHECK(envelope01(t, 2.2) == doctest::Approx(0.5f));
  CHECK(envelope01(t, 2.4) == 0.0f);
  CHECK(envelope01(t, 9.0) == 0.0f);
}

TEST_CASE("envelopeNeverJumpsMoreThan035BetweenFramesAt30Fps") {
  const FaceTimes t{0.5, 0.7, 1.5, 1.8};
  for (double phase = 0.0; phase < 1.0 / 30.0; phase += 0.001) {
    float prev = envelope01(t, phase);
    for (double s = phase + 1.0 / 30.0; s < 2.5; s += 1.0 / 30.0) {
      const float w = envelope01(t, s);
      CHECK(std::fabs(w - prev) <= 0.35f);
      prev = w;
    }
  }
}

TEST_CASE("envelopeSlopeIsZeroAtThePhaseBoundaries") {
  // C1: one millisecond around attackPeak and relax changes the weight by far less than a linear ramp.
  const FaceTimes t{0.0, 0.2, 1.0, 1.2};
  CHECK(1.0f - envelope01(t, 0.199) < 0.001f);
  CHECK(1.0f - envelope01(t, 1.001) < 0.001f);
  CHECK(envelope01(t, 0.001) < 0.001f);
}

TEST_CASE("degenerateEnvelopePhasesNeitherDivideByZeroNorJumpMoreThanNeeded") {
  const FaceTimes no_attack{1.0, 1.0, 2.0, 2.5};
  CHECK(envelope01(no_attack, 1.0) == 1.0f);  // a zero attack is a step at start, nothing else
  CHECK(envelope01(no_attack, 2.25) == doctest::Approx(0.5f));
  const FaceTimes no_decay{1.0, 1.5, 2.0, 2.0};
  CHECK(envelope01(no_decay, 1.999) == 1.0f);
  CHECK(envelope01(no_decay, 2.0) == 0.0f);
  const FaceTimes point{1.0, 1.0, 1.0, 1.0};
  for (double s : {0.5, 1.0, 1.5}) CHECK(envelope01(point, s) == 0.0f);
  const FaceTimes unordered{1.0, 3.0, 0.5, 2.0};  // attackPeak after end, relax before start
  for (double s = 0.0; s < 3.0; s += 0.01) {
    const float w = envelope01(unordered, s);
    CHECK(std::isfinite(w));
    CHECK(w >= 0.0f);
    CHECK(w <= 1.0f);
  }
  CHECK(std::isfinite(envelope01(no_attack, std::nan(""))));
}

TEST_CASE("persistentEnvelopeHoldsItsPeakAfterTheAttack") {
  const FaceTimes t{1.0, 1.5, 2.0, 2.2};
  CHECK(persistentEnvelope01(t, 0.5) == 0.0f);
  CHECK(persistentEnvelope01(t, 1.25) == doctest::Approx(0.5f));
  CHECK(persistentEnvelope01(t, 1.5) == 1.0f);
  CHECK(persistentEnvelope01(t, 100.0) == 1.0f);
  const FaceTimes instant{1.0, 1.0, 1.0, 1.0};
  CHECK(persistentEnvelope01(instant, 1.0) == 1.0f);
}

}  // TEST_SUITE
