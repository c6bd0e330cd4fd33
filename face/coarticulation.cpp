// Coarticulation by dominance functions: Cohen & Massaro 1993, "Modeling coarticulation in
// synthetic visual speech" (in Thalmann & Thalmann, Models and Techniques in Computer Animation).
// Each segment k has a target T_k and a dominance D_k(t) = a_k exp(-theta_k |tau|^c) that falls
// off with the distance tau from the segment's centre, with its own rate before (anticipation) and
// after (carry-over) the centre; a parameter is the dominance-weighted mean sum(D_k T_k) / sum(D_k).
// Choices made here, with reasons:
//   c = 1, and tau measured from a core around the centre (half the segment less 40 ms), so a long
//     vowel holds its shape instead of fading inside itself;
//   rates 14/s before and 18/s after a vowel (anticipation is wider, AsapRealizer's vowel rates
//     -0.2/0.05 point the same way, realization.md §1d), 22/s for consonants (magnitude 1.6, so
//     they win the mouth between vowels and each syllable opens and closes it); a share between
//     two segments changes at most (theta_1 + theta_2) / 4 per second, which keeps the change
//     between 30 Hz frames near 0.3;
//   the mean is faded in and out by the keys' reach: each D is tapered (smoothstep) to exactly 0
//     at 0.2 s outside its segment, and the result is scaled by the largest taper, so the mouth
//     leaves and returns to rest smoothly and is shut 0.2 s after the speech ends;
//   lip closure is its own parameter with its own magnitudes (Cohen & Massaro give each parameter
//     its own dominance): magnitude PP 4, FF 2.5, everything else 1, rate 22/s, so a bilabial wins
//     the lips at its centre over the neighbouring vowels, and the jaw closes with it
//     (jawOpen is scaled by 1 - closure^2), yet leaves the vowel between two bilabials open.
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
  float theta_closure;  // 1/s, both sides, for lip closure
  float jaw_open;
  float mouth_close;
  float mouth_funnel;
  float mouth_pucker;
  float closure;        // how much this viseme shuts the lips (PP 1, FF 0.6)
};

// Order of Viseme: sil PP FF TH DD kk CH SS nn RR aa E ih oh ou.
constexpr std::array<VisemeTarget, kVisemeCount> kTargets = {{
    {1.0f, 1.0f, 14.0f, 14.0f, 14.0f, 0.00f, 0.0f, 0.0f, 0.0f, 0.0f},  // sil
    {1.5f, 4.0f, 18.0f, 18.0f, 22.0f, 0.00f, 0.9f, 0.0f, 0.0f, 1.0f},  // PP
    {1.3f, 2.5f, 18.0f, 18.0f, 22.0f, 0.04f, 0.4f, 0.0f, 0.0f, 0.6f},  // FF
    {1.6f, 1.0f, 22.0f, 22.0f, 18.0f, 0.08f, 0.0f, 0.0f, 0.0f, 0.0f},  // TH
    {1.6f, 1.0f, 22.0f, 22.0f, 18.0f, 0.08f, 0.0f, 0.0f, 0.0f, 0.0f},  // DD
    {1.6f, 1.0f, 22.0f, 22.0f, 18.0f, 0.10f, 0.0f, 0.0f, 0.0f, 0.0f},  // kk
    {1.6f, 1.0f, 22.0f, 22.0f, 18.0f, 0.06f, 0.0f, 0.5f, 0.2f, 0.0f},  // CH
    {1.6f, 1.0f, 22.0f, 22.0f, 18.0f, 0.03f, 0.0f, 0.0f, 0.0f, 0.0f},  // SS
    {1.6f, 1.0f, 22.0f, 22.0f, 18.0f, 0.06f, 0.0f, 0.0f, 0.0f, 0.0f},  // nn
    {1.6f, 1.0f, 22.0f, 22.0f, 18.0f, 0.08f, 0.0f, 0.3f, 0.2f, 0.0f},  // RR
    {1.0f, 1.0f, 14.0f, 18.0f, 16.0f, 0.85f, 0.0f, 0.0f, 0.0f, 0.0f},  // aa
    {1.0f, 1.0f, 14.0f, 18.0f, 16.0f, 0.55f, 0.0f, 0.0f, 0.0f, 0.0f},  // E
    {1.0f, 1.0f, 14.0f, 18.0f, 16.0f, 0.38f, 0.0f, 0.0f, 0.0f, 0.0f},  // ih
    {1.0f, 1.0f, 14.0f, 18.0f, 16.0f, 0.62f, 0.0f, 0.6f, 0.2f, 0.0f},  // oh
    {1.0f, 1.0f, 14.0f, 18.0f, 16.0f, 0.22f, 0.0f, 0.3f, 0.7f, 0.0f},  // ou
}};

constexpr double kCore_s = 0.04;  // tau is measured from centre +- (half length - kCore_s)

struct Dominance {
  float shape;    // without the a_k factor
  float closure;
  float gate;     // the taper alone: how much this key is inside its reach
};

inline Dominance dominance(const VisemeKey& k, const VisemeTarget& target, double t) {
  const double lo = k.start_s - kCoarticulationLead_s;
  const double hi = k.end_s + kCoarticulationLag_s;
  if (t <= lo || t >= hi) return {0.0f, 0.0f, 0.0f};
  const double centre = 0.5 * (k.start_s + k.end_s);
  const double core = std::max(0.0, 0.5 * (k.end_s - k.start_s) - kCore_s);
  const double d = t - centre;
  const double tau = std::max(0.0, std::fabs(d) - core);
  const double theta = d < 0.0 ? target.theta_before : target.theta_after;
  float taper = 1.0f;
  if (t < k.start_s) taper = smooth01((t - lo) / kCoarticulationLead_s);
  else if (t > k.end_s) taper = 1.0f - smooth01((t - k.end_s) / kCoarticulationLag_s);
  // Single precision is plenty for a weight and several times cheaper than double exp.
  const float tau_f = static_cast<float>(tau);
  return {std::exp(-static_cast<float>(theta) * tau_f) * taper, std::exp(-target.theta_closure * tau_f) * taper,
          taper};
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
  float sum = 0.0f, sum_closure = 0.0f, gate = 0.0f;
  float jaw = 0.0f, funnel = 0.0f, pucker = 0.0f, close = 0.0f, closure = 0.0f;
  for (std::size_t i = first; i < n && keys[i].start_s - kCoarticulationLead_s < t; ++i) {
    const VisemeKey& k = keys[i];
    const VisemeTarget& target = kTargets[index(k.viseme)];
    const Dominance d = dominance(k, target, t);
    if (d.gate <= 0.0f) continue;
    const float da = d.shape * target.alpha;
    const float dc = d.closure * target.alpha_closure;
    const float w = k.weight01;
    gate = std::max(gate, d.gate);
    sum += da;
    sum_closure += dc;
    viseme[index(k.viseme)] += da * w;
    jaw += da * w * target.jaw_open;
    funnel += da * w * target.mouth_funnel;
    pucker += da * w * target.mouth_pucker;
    close += dc * w * target.mouth_close;
    closure += dc * w * target.closure;
  }

  // Dominance-weighted means (Cohen & Massaro), faded in and out by the keys' reach.
  const float inv = sum > 1e-20f ? gate / sum : 0.0f;
  const float inv_closure = sum_closure > 1e-20f ? gate / sum_closure : 0.0f;
  for (std::size_t v = 0; v < kVisemeCount; ++v) out->viseme[v] = viseme[v] * inv;
  const float shut = closure * inv_closure;
  const float open = 1.0f - shut * shut;
  (*out)[Arkit::jawOpen] = jaw * inv * open;
  (*out)[Arkit::mouthClose] = close * inv_closure;
  (*out)[Arkit::mouthFunnel] = funnel * inv * open;
  (*out)[Arkit::mouthPucker] = pucker * inv;
  if (out_activity01) *out_activity01 = gate;
  return true;
}

}  // namespace anima::face
