// Spontaneous and gaze-evoked blinks, and the lids following vertical gaze.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "face/channels.h"

namespace anima::face {

// Blink shape: eyelids closed at kBlinkClose_s after the start, held kBlinkHold_s, open again
// kBlinkOpen_s later (a blink closes about twice as fast as it opens).
inline constexpr double kBlinkClose_s = 0.07;
inline constexpr double kBlinkHold_s = 0.02;
inline constexpr double kBlinkOpen_s = 0.18;
inline constexpr double kBlinkDuration_s = kBlinkClose_s + kBlinkHold_s + kBlinkOpen_s;

// Plans blink start times over [0, duration_s) seconds (relative to the caller's origin) into
// out_starts_s (cleared first), sorted, at least 0.4 s apart. Spontaneous intervals are
// 0.4 s + log-normal, 26 blinks/min on average (conversation). Each gaze shift (seconds, any
// order) evokes a blink at its onset with probability 0.5 and restarts the interval.
// Deterministic: the same arguments give the same blinks on every platform (splitmix64).
void planBlinks(double duration_s, std::uint64_t seed, std::span<const double> gaze_shift_times_s,
                std::vector<double>& out_starts_s);

// Lid closure in [0,1] at t_s for blinks starting at `starts_s` (sorted; as planBlinks gives):
// smoothstep closing over kBlinkClose_s, hold, smoothstep opening over kBlinkOpen_s. O(log n).
float blinkWeight01(std::span<const double> starts_s, double t_s);

// Adds the lid movement that goes with eye pitch to `out` (both eyes): eye_pitch_rad > 0 looks
// down (a rotation about the head's +x axis in glTF's y-up, z-forward frame), which lowers the
// upper lids (eyeBlink* up to 0.35 and eyeLookDown* up to 1 at 0.6 rad); < 0 looks up, which
// raises them (eyeWide* up to 0.25, eyeLookUp* up to 1 at 0.5 rad). A character whose eyes are
// bones should not bind eyeLook*. Does not clamp.
void eyelidsFollowPitch(float eye_pitch_rad, FaceWeights& out);

}  // namespace anima::face
