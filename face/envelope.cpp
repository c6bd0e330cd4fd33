// Attack-sustain-decay envelope on BML face sync points. AsapRealizer's MorphFU ramps linearly
// (realization.md §1f), which makes a corner in the weight curve at attackPeak and relax; a
// smoothstep ramp has zero slope at both ends of each phase, so the weight is C1 through them.
#include "face/envelope.h"

#include <algorithm>

namespace anima::face {

float envelope01(const FaceTimes& times, double t_s) {
  const double start = times.start_s;
  const double end = std::max(times.end_s, start);
  if (!(t_s >= start) || t_s >= end) return 0.0f;
  const double peak = std::clamp(times.attack_peak_s, start, end);
  const double relax = std::clamp(times.relax_s, peak, end);
  if (t_s < peak) return smooth01((t_s - start) / (peak - start));
  if (t_s <= relax) return 1.0f;
  return 1.0f - smooth01((t_s - relax) / (end - relax));
}

float persistentEnvelope01(const FaceTimes& times, double t_s) {
  const double start = times.start_s;
  if (!(t_s >= start)) return 0.0f;
  const double peak = std::max(times.attack_peak_s, start);
  if (t_s >= peak) return 1.0f;
  return smooth01((t_s - start) / (peak - start));
}

}  // namespace anima::face
