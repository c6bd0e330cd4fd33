// Coarticulation by dominance functions: Cohen & Massaro 1993, "Modeling coarticulation in
// synthetic visual speech" (in Thalmann & Thalmann, Models and Techniques in Computer Animation).
// Each segment k has a target T_k and a dominance D_k(t) = a_k exp(-theta_k |tau|^c) that falls
// off with the distance tau from the segment's centre, with its own rate before (anticipation) and
// after (carry-over) the centre; a parameter is the dominance-weighted mean sum(D_k T_k) / sum(D_k).
// Choices made here, with reasons:
//   c = 1, and tau measured from a core around the centre (half the segment less 40 ms), so a long
//     vowel holds its shape instead of fading inside itself;
//   rates 10/s before and 14/s after a vowel (anticipation is wider, AsapRealizer's vowel rates
//     -0.2/0.05 point the same way, realization.md §1d), 16/s for consonants; at most 16/s keeps
//     the change between 30 Hz frames under 0.3;
//   a small constant rest dominance r joins the denominator, so weights fall to 0 away from speech
//     instead of staying normalised at 1; each D is also tapered to exactly 0 at 0.2 s outside the
//     segment, so the mouth is shut 0.2 s after the speech ends;
//   lip closure is its own parameter with its own magnitudes (Cohen & Massaro give each parameter
//     its own dominance): PP 8, FF 4, everything else 1, so a bilabial wins the lips at its centre
//     over the neighbouring vowels and the jaw closes with it.
#include "face/coarticulation.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "face/envelope.h"

namespace anima::face {

namespace {

struct VisemeTarget {
  float alpha;          // dominance magnitude for the shape parameters and viseme weights
  float alpha_closure;  // dominance magnitude for lip closure
  float theta_before;   // 1/s, t before the centre
  float theta_after;    // 1/s, t after the centre
  float jaw_open;
  float mouth_close;
  float mouth_funnel;
  float mouth_pucker;
  float closure;        // how much this viseme shuts the lips (PP 1, FF 0.6)
};

// Order of Viseme: sil PP FF TH DD kk CH SS nn RR aa E ih oh ou.
constexpr std::array<VisemeTarget, kVisemeCount> kTargets = {{
    {1.0f, 1.0f, 14.0f, 14.0f, 0.00f, 0.0f, 0.0f, 0.0f, 0.0f},  // sil
    {1.2f, 8.0f, 16.0f, 16.0f, 0.00f, 0.9f, 0.0f, 0.0f, 1.0f},  // PP
    {1.0f, 4.0f, 16.0f, 16.0f, 0.05f, 0.4f, 0.0f, 0.0f, 0.6f},  // FF
    {0.8f, 1.0f, 16.0f, 16.0f, 0.12f, 0.0f, 0.0f, 0.0f, 0.0f},  // TH
    {0.8f, 1.0f, 16.0f, 16.0f, 0.12f, 0.0f, 0.0f, 0.0f, 0.0f},  // DD
    {0.8f, 1.0f, 16.0f, 16.0f, 0.15f, 0.0f, 0.0f, 0.0f, 0.0f},  // kk
    {0.9f, 1.0f, 16.0f, 16.0f, 0.10f, 0.0f, 0.5f, 0.2f, 0.0f},  // CH
    {0.8f, 1.0f, 16.0f, 16.0f, 0.05f, 0.0f, 0.0f, 0.0f, 0.0f},  // SS
    {0.8f, 1.0f, 16.0f, 16.0f, 0.10f, 0.0f, 0.0f, 0.0f, 0.0f},  // nn
    {0.8f, 1.0f, 16.0f, 16.0f, 0.12f, 0.0f, 0.3f, 0.2f, 0.0f},  // RR
    {1.0f, 1.0f, 10.0f, 14.0f, 0.70f, 0.0f, 0.0f, 0.0f, 0.0f},  // aa
    {1.0f, 1.0f, 10.0f, 14.0f, 0.40f, 0.0f, 0.0f, 0.0f, 0.0f},  // E
    {1.0f, 1.0f, 10.0f, 14.0f, 0.25f, 0.0f, 0.0f, 0.0f, 0.0f},  // ih
    {1.0f, 1.0f, 10.0f, 14.0f, 0.45f, 0.0f, 0.6f, 0.2f, 0.0f},  // oh
    {1.0f, 1.0f, 10.0f, 14.0f, 0.20f, 0.0f, 0.3f, 0.7f, 0.0f},  // ou
}};

constexpr float kRest = 0.02f;          // rest dominance
constexpr double kCore_s = 0.04;        // tau is measured from centre +- (half length - kCore_s)

// Unscaled dominance of key k at t (the a_k factor is applied by the caller).
inline float dominance(const VisemeKey& k, const VisemeTarget& target, double t) {
  const double lo = k.start_s - kCoarticulationLead_s;
  const double hi = k.end_s + kCoarticulationLag_s;
  if (t <= lo || t >= hi) return 0.0f;
  const double centre = 0.5 * (k.start_s + k.end_s);
  const double core = std::max(0.0, 0.5 * (k.end_s - k.start_s) - kCore_s);
  const double d = t - centre;
  const double tau = std::max(0.0, std::fabs(d) - core);
  const double theta = d < 0.0 ? target.theta_before : target.theta_after;
  float taper = 1.0f;
  if (t < k.start_s) taper = smooth01((t - lo) / kCoarticulationLead_s);
  else if (t > k.end_s) taper = 1.0f - smooth01((t - k.end_s) / kCoarticulationLag_s);
  return static_cast<float>(std::exp(-theta * tau)) * taper;
}

}  // namespace

bool VisemeJob::validate() const {
  return out != nullptr && std::isfinite(t_s) && (cursor == nullptr || *cursor <= keys.size());
}

bool VisemeJob::run() const {
  if (!validate()) return false;
  const double t = t_s;
  const std::size_t n = keys.size();
  std::size_t first;
  if (cursor) {
    first = *cursor;
    while (first > 0 && keys[first - 1].end_s + kCoarticulationLag_s > t) --first;
    while (first < n && keys[first].end_s + kCoarticulationLag_s <= t) ++first;
    *cursor = first;
  } else {
    first = static_cast<std::size_t>(
        std::partition_point(keys.begin(), keys.end(),
                             [t](const VisemeKey& k) { return k.end_s + kCoarticulationLag_s <= t; }) -
        keys.begin());
  }

  std::array<float, kVisemeCount> viseme{};
  float sum = 0.0f, sum_closure = 0.0f;
  float jaw = 0.0f, funnel = 0.0f, pucker = 0.0f, close = 0.0f, closure = 0.0f;
  for (std::size_t i = first; i < n && keys[i].start_s - kCoarticulationLead_s < t; ++i) {
    const VisemeKey& k = keys[i];
    const VisemeTarget& target = kTargets[index(k.viseme)];
    const float d = dominance(k, target, t);
    if (d <= 0.0f) continue;
    const float da = d * target.alpha;
    const float dc = d * target.alpha_closure;
    const float w = k.weight01;
    sum += da;
    sum_closure += dc;
    viseme[index(k.viseme)] += da * w;
    jaw += da * w * target.jaw_open;
    funnel += da * w * target.mouth_funnel;
    pucker += da * w * target.mouth_pucker;
    close += dc * w * target.mouth_close;
    closure += dc * w * target.closure;
  }

  const float inv = 1.0f / (sum + kRest);
  const float inv_closure = 1.0f / (sum_closure + kRest);
  for (std::size_t v = 0; v < kVisemeCount; ++v) out->viseme[v] = viseme[v] * inv;
  const float shut = closure * inv_closure;
  (*out)[Arkit::jawOpen] = jaw * inv * (1.0f - shut);
  (*out)[Arkit::mouthClose] = close * inv_closure;
  (*out)[Arkit::mouthFunnel] = funnel * inv * (1.0f - shut);
  (*out)[Arkit::mouthPucker] = pucker * inv;
  if (out_activity01) *out_activity01 = sum * inv;
  return true;
}

}  // namespace anima::face
