// One frame of face: envelopes of the face programs, same-AU resolution, AU -> ARKit, speech
// coarticulation with a VRM-style mouth override (VRM 1.0 expression overrideMouth "blend",
// realization.md §1f), eyelid-gaze coupling and blinks. The rules are stated in face_frame.h.
#include "face/face_frame.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "face/blinks.h"
#include "face/coarticulation.h"
#include "face/fap.h"

namespace anima::face {

namespace {

constexpr int kAuSlots = 65;
constexpr int kFapSlots = 69;

constexpr std::array<float, kArkitCount> kSpeechOverride = [] {
  std::array<float, kArkitCount> o{};
  using A = Arkit;
  for (A a : {A::jawOpen, A::jawForward, A::mouthClose, A::mouthFunnel, A::mouthPucker, A::mouthRollLower,
              A::mouthRollUpper, A::mouthShrugLower, A::mouthShrugUpper, A::mouthPressLeft, A::mouthPressRight,
              A::mouthLowerDownLeft, A::mouthLowerDownRight, A::mouthUpperUpLeft, A::mouthUpperUpRight,
              A::cheekPuff, A::tongueOut})
    o[index(a)] = 1.0f;
  for (A a : {A::jawLeft, A::jawRight, A::mouthLeft, A::mouthRight, A::mouthStretchLeft, A::mouthStretchRight})
    o[index(a)] = 0.5f;
  for (A a : {A::mouthSmileLeft, A::mouthSmileRight, A::mouthFrownLeft, A::mouthFrownRight, A::mouthDimpleLeft,
              A::mouthDimpleRight})
    o[index(a)] = 0.3f;
  return o;
}();

bool ordered(const FaceProgram& p) {
  const FaceTimes& t = p.times;
  if (!std::isfinite(t.start_s) || !std::isfinite(t.attack_peak_s) || t.start_s > t.attack_peak_s) return false;
  if (p.persistent) return true;
  return std::isfinite(t.relax_s) && std::isfinite(t.end_s) && t.attack_peak_s <= t.relax_s && t.relax_s <= t.end_s;
}

bool before(const FaceProgram& a, const FaceProgram& b) {
  return a.times.start_s < b.times.start_s || (a.times.start_s == b.times.start_s && a.order <= b.order);
}

float clamp01(float v) { return v < 0.0f ? 0.0f : v > 1.0f ? 1.0f : v; }

}  // namespace

bool makeFaceProgram(const Expression& e, const FaceTimes& times, float amount01, bool persistent,
                     std::uint16_t order, FaceProgram& out) {
  if (e.aus.size() > kMaxProgramAus) return false;
  out = FaceProgram{};
  out.times = times;
  out.amount01 = amount01;
  out.persistent = persistent;
  out.order = order;
  std::copy(e.aus.begin(), e.aus.end(), out.aus.begin());
  out.au_count = static_cast<std::uint8_t>(e.aus.size());
  return true;
}

bool FaceFrameJob::validate() const {
  if (!out || !std::isfinite(t_s) || !std::isfinite(eye_pitch_rad)) return false;
  if (viseme_cursor && *viseme_cursor > visemes.size()) return false;
  for (std::size_t i = 0; i < programs.size(); ++i) {
    const FaceProgram& p = programs[i];
    if (i > 0 && !before(programs[i - 1], p)) return false;
    if (p.au_count > kMaxProgramAus || !(p.amount01 >= 0.0f && p.amount01 <= 1.0f) || !ordered(p)) return false;
    if (p.fap < 0 || p.fap > 68 || !std::isfinite(p.fap_value)) return false;
    for (std::size_t k = 0; k < p.au_count; ++k) {
      const AuActivation& a = p.aus[k];
      if (!(isClaimedAu(a.au) || isHeadAu(a.au))) return false;
      if (!(a.intensity01 >= 0.0f && a.intensity01 <= 1.0f)) return false;
    }
  }
  return true;
}

bool FaceFrameJob::run() const {
  if (!validate()) return false;

  // Same-AU resolution: programs arrive earliest first, so each crossfades over the earlier ones.
  // Slots are (AU, side) and FAP numbers; the masks list the touched ones, so only those are read.
  std::array<float, kAuSlots * 3> au{};
  std::array<float, kFapSlots> fap{};
  std::array<std::uint64_t, (kAuSlots * 3 + 63) / 64> au_touched{};
  std::array<std::uint64_t, (kFapSlots + 63) / 64> fap_touched{};
  for (std::size_t i = 0; i < programs.size(); ++i) {
    const FaceProgram& p = programs[i];
    float env = p.persistent ? persistentEnvelope01(p.times, t_s) : envelope01(p.times, t_s);
    // A later faceShift replaces this one as the rest face, all of it, as its attack goes on.
    if (p.persistent)
      for (std::size_t j = i + 1; j < programs.size() && env > 0.0f; ++j)
        if (programs[j].persistent) env *= 1.0f - persistentEnvelope01(programs[j].times, t_s);
    if (env <= 0.0f) continue;
    const float target = p.amount01 * env;
    for (std::size_t k = 0; k < p.au_count; ++k) {
      const AuActivation& a = p.aus[k];
      if (isHeadAu(a.au)) continue;
      const std::size_t s = static_cast<std::size_t>(a.au) * 3 + static_cast<std::size_t>(a.side);
      au[s] = au[s] * (1.0f - env) + a.intensity01 * target;
      au_touched[s / 64] |= std::uint64_t{1} << (s % 64);
    }
    if (p.fap > 0) {
      const std::size_t f = static_cast<std::size_t>(p.fap);
      fap[f] = fap[f] * (1.0f - env) + static_cast<float>(p.fap_value) * target;
      fap_touched[f / 64] |= std::uint64_t{1} << (f % 64);
    }
  }

  FaceWeights face{};
  for (std::size_t word = 0; word < au_touched.size(); ++word) {
    for (std::uint64_t bits = au_touched[word]; bits != 0; bits &= bits - 1) {
      const std::size_t s = word * 64 + static_cast<std::size_t>(std::countr_zero(bits));
      addAu({static_cast<std::uint8_t>(s / 3), static_cast<Side>(s % 3), 1.0f}, au[s], face);
    }
  }
  for (std::size_t word = 0; word < fap_touched.size(); ++word) {
    for (std::uint64_t bits = fap_touched[word]; bits != 0; bits &= bits - 1) {
      const std::size_t f = word * 64 + static_cast<std::size_t>(std::countr_zero(bits));
      addFap(static_cast<int>(f), fap[f], 1.0f, face);
    }
  }
  eyelidsFollowPitch(eye_pitch_rad, face);

  FaceWeights speech{};
  float activity = 0.0f;
  if (!visemes.empty()) {
    const VisemeJob job{visemes, t_s, viseme_cursor, &speech, &activity};
    job.run();
  }

  for (std::size_t c = 0; c < kArkitCount; ++c)
    out->arkit[c] = clamp01(face.arkit[c] * (1.0f - activity * kSpeechOverride[c]) + speech.arkit[c]);
  for (std::size_t v = 0; v < kVisemeCount; ++v) out->viseme[v] = clamp01(speech.viseme[v]);

  const float b = blinkWeight01(blinks, t_s);
  if (b > 0.0f) {
    for (Arkit lid : {Arkit::eyeBlinkLeft, Arkit::eyeBlinkRight}) {
      float& w = (*out)[lid];
      w = w + b * (1.0f - w);
    }
    (*out)[Arkit::eyeWideLeft] *= 1.0f - b;
    (*out)[Arkit::eyeWideRight] *= 1.0f - b;
  }
  return true;
}

}  // namespace anima::face
