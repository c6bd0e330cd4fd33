// Band-limited interpolation (Smith 2002, CCRMA "Digital Audio Resampling Home Page"): each
// output sample is the input convolved with a windowed sinc centred on its position in input
// time. The kernel spans kHalfTaps zero crossings each side, stretched when downsampling so that
// its cutoff follows the lower of the two Nyquist rates.
#include "audio/resample.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace anima::audio {
namespace {

constexpr int kHalfTaps = 16;

double sinc(double x) { return x == 0.0 ? 1.0 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x); }
// Blackman window over [-1, 1].
double blackman(double u) {
  if (u <= -1.0 || u >= 1.0) return 0.0;
  const double a = std::numbers::pi * (u + 1.0);
  return 0.42 - 0.5 * std::cos(a) + 0.08 * std::cos(2.0 * a);
}

}  // namespace

void resample(std::span<const float> in, int in_rate_hz, int out_rate_hz, std::vector<float>& out) {
  out.clear();
  if (in.empty() || in_rate_hz <= 0 || out_rate_hz <= 0) return;
  if (in_rate_hz == out_rate_hz) {
    out.assign(in.begin(), in.end());
    return;
  }
  const auto in_rate = static_cast<int64_t>(in_rate_hz), out_rate = static_cast<int64_t>(out_rate_hz);
  const auto n_in = static_cast<int64_t>(in.size());
  const int64_t n_out = (n_in * out_rate + in_rate / 2) / in_rate;
  // Cutoff as a fraction of the input Nyquist rate; 0.95 leaves room for the transition band.
  const double ratio = std::min(1.0, static_cast<double>(out_rate) / static_cast<double>(in_rate));
  const double cutoff = 0.95 * ratio;
  const double half_width = kHalfTaps / cutoff;  // in input samples
  out.resize(static_cast<size_t>(n_out));
  for (int64_t j = 0; j < n_out; ++j) {
    // Position of output sample j in input samples: j * in_rate / out_rate, exactly.
    const int64_t whole = (j * in_rate) / out_rate;
    const double frac = static_cast<double>((j * in_rate) % out_rate) / static_cast<double>(out_rate);
    const double centre = static_cast<double>(whole) + frac;
    const auto first = static_cast<int64_t>(std::ceil(centre - half_width));
    const auto last = static_cast<int64_t>(std::floor(centre + half_width));
    double acc = 0.0;
    for (int64_t k = std::max<int64_t>(first, 0); k <= std::min(last, n_in - 1); ++k) {
      const double d = static_cast<double>(k) - centre;
      acc += static_cast<double>(in[static_cast<size_t>(k)]) * cutoff * sinc(cutoff * d) * blackman(d / half_width);
    }
    out[static_cast<size_t>(j)] = static_cast<float>(acc);
  }
}

std::vector<float> resample(std::span<const float> in, int in_rate_hz, int out_rate_hz) {
  std::vector<float> out;
  resample(in, in_rate_hz, out_rate_hz, out);
  return out;
}

}  // namespace anima::audio
