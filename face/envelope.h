// Face behaviour envelopes over the BML 1.0 face sync points start <= attackPeak <= relax <= end
// (bml-1.0.md §4): eased attack, sustain, eased decay.
#pragma once

namespace anima::face {

// Absolute times in seconds on the realizer's clock.
struct FaceTimes {
  double start_s = 0.0;
  double attack_peak_s = 0.0;
  double relax_s = 0.0;
  double end_s = 0.0;
};

// 0 before start and from end on; smoothstep (C1) from 0 at start to 1 at attackPeak; 1 until
// relax; smoothstep down to 0 at end. Out-of-order times are clamped into start..end (attackPeak
// first, then relax) instead of failing. A zero-length attack or decay is a step, the only jump
// such timing allows; nothing divides by a zero length.
float envelope01(const FaceTimes& times, double t_s);

// The persistent form (faceShift): 0 before start, smoothstep up to 1 at attackPeak, then 1 for
// ever (relax and end are ignored: a shift holds until something replaces it).
float persistentEnvelope01(const FaceTimes& times, double t_s);

// smoothstep on x in [0,1] (clamped): 3x^2 - 2x^3.
inline float smooth01(double x) {
  if (x <= 0.0) return 0.0f;
  if (x >= 1.0) return 1.0f;
  return static_cast<float>(x * x * (3.0 - 2.0 * x));
}

}  // namespace anima::face
