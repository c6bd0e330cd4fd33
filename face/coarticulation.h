// Lip-sync coarticulation: timed viseme keys to viseme weights and jaw/lip channels at one time,
// by dominance functions (Cohen & Massaro 1993).
#pragma once

#include <cstddef>
#include <span>

#include "face/channels.h"
#include "face/visemes.h"

namespace anima::face {

// Evaluates speech keys at t_s. Writes all 15 out->viseme weights and the four ARKit channels
// speech owns (jawOpen, mouthClose, mouthFunnel, mouthPucker), leaves the other 48 untouched.
// Weights are continuous in t_s; every channel is 0 from 0.2 s after the last key's end and
// before 0.2 s ahead of the first key's start; bilabials (PP) close the lips at their centre
// (mouthClose high, jawOpen near 0), labiodentals (FF) nearly so. No allocation.
struct VisemeJob {
  // Keys satisfying validVisemeKeys() (sorted, non-overlapping order of ends); absolute seconds.
  std::span<const VisemeKey> keys;
  double t_s = 0.0;  // absolute seconds
  // Optional per-character state: the first key that may still act. With it, evaluating times that
  // move forward is O(1) per call; moving backwards is handled. Without it, a binary search.
  std::size_t* cursor = nullptr;
  FaceWeights* out = nullptr;
  // Optional: how much speech drives the mouth now, ratio in [0,1] (0 far from any key, ~1 while
  // talking); the frame job uses it to fade expression mouth shapes under speech.
  float* out_activity01 = nullptr;

  // False if out is null, t_s is not finite or *cursor > keys.size().
  bool validate() const;
  // Runs validate() first; false (outputs untouched) if it fails.
  bool run() const;
};

// How far a key reaches in time beyond its own span, seconds (anticipation before start_s,
// carry-over after end_s).
inline constexpr double kCoarticulationLead_s = 0.2;
inline constexpr double kCoarticulationLag_s = 0.2;

}  // namespace anima::face
