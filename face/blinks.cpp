// Blinks. Rate: Bentivoglio et al. 1997, "Analysis of blink rate patterns in normal subjects"
// (Movement Disorders 12(6)): 150 adults, 17/min at rest, 26/min in conversation, 4.5/min reading,
// with positively skewed intervals, here 0.4 s refractory + log-normal (sigma 0.6). Gaze-evoked
// blinks: Evinger et al. 1994, "Not looking while leaping: the linkage of blinking and saccadic
// gaze shifts" (Exp Brain Res 100): large gaze shifts are usually accompanied by a blink starting
// with the shift; without the amplitude here, a fixed probability of 0.5. Shape: a fast closing
// and a slower opening phase (Evinger, Manning & Sibony 1991, "Eyelid movements: mechanisms and
// normal data"), as SmartBody's eyelid controller does (realization.md §1e). Lids follow vertical
// gaze: Becker & Fuchs 1988, "Lid-eye coordination during vertical gaze changes in man and monkey".
#include "face/blinks.h"

#include <algorithm>
#include <cmath>

#include "face/envelope.h"

namespace anima::face {

namespace {

constexpr double kRefractory_s = 0.4;
constexpr double kMeanInterval_s = 60.0 / 26.0;
constexpr double kSigma = 0.6;
// Log-normal mean exp(mu + sigma^2 / 2) = kMeanInterval_s - kRefractory_s.
const double kMu = std::log(kMeanInterval_s - kRefractory_s) - 0.5 * kSigma * kSigma;
constexpr double kGazeBlinkProbability = 0.5;

// splitmix64 (Steele, Lea & Flood 2014): tiny, and the same sequence everywhere.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in (0, 1).
  double uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }
  // Standard normal by Box-Muller.
  double normal() {
    const double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  double interval() { return kRefractory_s + std::exp(kMu + kSigma * normal()); }
};

}  // namespace

void planBlinks(double duration_s, std::uint64_t seed, std::span<const double> gaze_shift_times_s,
                std::vector<double>& out_starts_s) {
  out_starts_s.clear();
  if (!(duration_s > 0.0)) return;
  std::vector<double> gaze(gaze_shift_times_s.begin(), gaze_shift_times_s.end());
  std::sort(gaze.begin(), gaze.end());
  SplitMix64 rng{seed};
  double last = -kRefractory_s;
  double next = rng.uniform() * rng.interval();
  std::size_t g = 0;
  for (;;) {
    if (g < gaze.size() && gaze[g] < next) {
      const double t = gaze[g++];
      if (!(t >= 0.0 && t < duration_s) || t - last < kRefractory_s) continue;
      if (rng.uniform() >= kGazeBlinkProbability) continue;
      out_starts_s.push_back(t);
      last = t;
      next = t + rng.interval();
      continue;
    }
    if (next >= duration_s) break;
    out_starts_s.push_back(next);
    last = next;
    next += rng.interval();
  }
}

namespace {

float oneBlink(double dt) {
  if (dt < 0.0 || dt >= kBlinkDuration_s) return 0.0f;
  if (dt < kBlinkClose_s) return smooth01(dt / kBlinkClose_s);
  if (dt < kBlinkClose_s + kBlinkHold_s) return 1.0f;
  return 1.0f - smooth01((dt - kBlinkClose_s - kBlinkHold_s) / kBlinkOpen_s);
}

}  // namespace

float blinkWeight01(std::span<const double> starts_s, double t_s) {
  auto it = std::upper_bound(starts_s.begin(), starts_s.end(), t_s);
  float w = 0.0f;
  // Blinks closer than one blink's length overlap: the two latest starts can both act.
  for (int k = 0; k < 2 && it != starts_s.begin(); ++k) {
    --it;
    w = std::max(w, oneBlink(t_s - *it));
  }
  return w;
}

void eyelidsFollowPitch(float eye_pitch_rad, FaceWeights& out) {
  if (!std::isfinite(eye_pitch_rad)) return;
  if (eye_pitch_rad > 0.0f) {
    const float down = std::min(eye_pitch_rad / 0.6f, 1.0f);
    out[Arkit::eyeLookDownLeft] += down;
    out[Arkit::eyeLookDownRight] += down;
    out[Arkit::eyeBlinkLeft] += 0.35f * down;
    out[Arkit::eyeBlinkRight] += 0.35f * down;
  } else if (eye_pitch_rad < 0.0f) {
    const float up = std::min(-eye_pitch_rad / 0.5f, 1.0f);
    out[Arkit::eyeLookUpLeft] += up;
    out[Arkit::eyeLookUpRight] += up;
    out[Arkit::eyeWideLeft] += 0.25f * up;
    out[Arkit::eyeWideRight] += 0.25f * up;
  }
}

}  // namespace anima::face
