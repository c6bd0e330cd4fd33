// The face part of one frame: face programs (compiled faceLexeme / faceFacs / faceShift / face /
// FML fap behaviours), speech visemes, blinks and gaze pitch -> one FaceWeights.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "face/channels.h"
#include "face/envelope.h"
#include "face/expressions.h"
#include "face/facs.h"
#include "face/visemes.h"

namespace anima::face {

inline constexpr std::size_t kMaxProgramAus = 12;

// One face behaviour, compiled once: an AU set (and/or one MPEG-4 FAP) under one envelope.
struct FaceProgram {
  FaceTimes times;              // absolute seconds
  float amount01 = 0.5f;        // BML amount, ratio in [0,1]; scales every AU linearly
  bool persistent = false;      // faceShift: attack, then hold for ever (persistentEnvelope01)
  std::uint16_t order = 0;      // tie-break between programs with the same start (later = higher)
  std::array<AuActivation, kMaxProgramAus> aus{};
  std::uint8_t au_count = 0;
  int fap = 0;                  // MPEG-4 FAP 1..68, 0 = none
  double fap_value = 0.0;       // FAP units (see fap.h)
};

// A program from an expression (findExpression at compile time, never per frame). False when the
// expression has more than kMaxProgramAus AUs (none in the table has).
bool makeFaceProgram(const Expression& e, const FaceTimes& times, float amount01, bool persistent,
                     std::uint16_t order, FaceProgram& out);

// Blend rule, per frame:
//  - Same AU (and side) in two programs: BML 1.0 leaves conflicts on one channel under MERGE
//    undefined (bml-1.0.md §2), so the later-starting program (then the higher order) wins that AU
//    while it is active, crossfading by its own envelope: v = v_earlier * (1 - env) + amount *
//    intensity * env. When it relaxes, the earlier one comes back smoothly. Same for one FAP.
//  - A faceShift (persistent program) is the rest face: a later faceShift replaces an earlier one
//    entirely (all its AUs, not only the shared ones), crossfading over its own attack; a NEUTRAL
//    faceShift (no AUs) thus returns the face to rest.
//  - Different AUs add on the ARKit channels (FACS actions are additive; a max would hide AU6's
//    share of eyeSquint under AU7's), clamped to [0,1] at the end.
//  - Speech overrides the mouth in proportion to its activity (VRM overrideMouth "blend"): channels
//    speech owns (jaw, lip closure, pucker, funnel, press, roll, shrug, lip raise/lower) fade out
//    fully under speech, the lip-corner shapes (smile, frown, dimple) keep 70 % and stretch/sideways
//    50 %; speech's own values are added on top. A smile while talking still opens the mouth.
//  - Eyelids follow eye pitch; blinks close the lids over whatever an expression does
//    (lid = e + b (1 - e)) and cancel eyeWide while closed.
// No allocation, no string lookup. Writes every channel of *out.
struct FaceFrameJob {
  std::span<const FaceProgram> programs;  // sorted by (times.start_s, order)
  std::span<const VisemeKey> visemes;     // validVisemeKeys(); may be empty
  std::size_t* viseme_cursor = nullptr;   // optional per-character state for VisemeJob
  std::span<const double> blinks;         // blink starts, sorted (planBlinks)
  double t_s = 0.0;                       // absolute seconds
  float eye_pitch_rad = 0.0f;             // > 0 looks down (see eyelidsFollowPitch)
  FaceWeights* out = nullptr;

  // False if out is null, t_s or eye_pitch_rad is not finite, programs are not sorted, a program
  // has au_count > 12, amount01 outside [0,1], times out of order (start <= attackPeak <= relax <=
  // end; end is not checked for persistent programs), an AU that is neither claimed nor a head AU,
  // a FAP outside 0..68, or *viseme_cursor > visemes.size().
  bool validate() const;
  // Runs validate() first; false (out untouched) if it fails.
  bool run() const;
};

}  // namespace anima::face
