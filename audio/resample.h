// Sample-rate conversion of mono signals by band-limited interpolation (Smith, "Digital Audio
// Resampling", CCRMA, 2002): a Blackman-windowed sinc, cut off below the lower Nyquist rate.
#pragma once

#include <span>
#include <vector>

namespace anima::audio {

// in at in_rate_hz to out at out_rate_hz (both > 0); out is overwritten (capacity reused) and
// has round(in.size() * out_rate_hz / in_rate_hz) samples. Same rates: a copy. Deterministic:
// output sample phases come from integer arithmetic.
void resample(std::span<const float> in, int in_rate_hz, int out_rate_hz, std::vector<float>& out);
std::vector<float> resample(std::span<const float> in, int in_rate_hz, int out_rate_hz);

}  // namespace anima::audio
