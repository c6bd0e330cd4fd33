// Band-limited interpolation (Smith 2002, CCRMA "Digital Audio Resampling Home Page"): each
// output sample is the input convolved with a windowed sinc centred on its position in input
// time. The kernel spans kHalfTaps zero crossings each side, stretched when downsampling so that
// its cutoff follows the lower of the two Nyquist rates.
#include "audio/resample.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <vector>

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
  // Output sample j sits at whole + frac input samples, frac = ((j * in) mod out) / out: a rational
  // ratio has out / gcd(in, out) distinct fractions, so each one's kernel is computed once
  // (polyphase) instead of a sine and two cosines per tap per sample.
  const int64_t phases = out_rate / std::gcd(in_rate, out_rate);
  const auto reach = static_cast<int64_t>(std::ceil(half_width)) + 1;  // taps each side of the centre
  const int64_t width = 2 * reach + 1;
  const bool tabled = phases * width <= (int64_t{1} << 20);
  std::vector<double> table;
  if (tabled) {
    table.resize(static_cast<size_t>(phases * width));
    const int64_t step = out_rate / phases;  // frac = (p * step) / out_rate for phase p
    for (int64_t p = 0; p < phases; ++p) {
      const double frac = static_cast<double>(p * step) / static_cast<double>(out_rate);
      for (int64_t r = -reach; r <= reach; ++r) {
        const double d = static_cast<double>(r) - frac;
        table[static_cast<size_t>(p * width + r + reach)] =
            std::abs(d) <= half_width ? cutoff * sinc(cutoff * d) * blackman(d / half_width) : 0.0;
      }
    }
  }
  for (int64_t j = 0; j < n_out; ++j) {
    // Position of output sample j in input samples: j * in_rate / out_rate, exactly.
    const int64_t whole = (j * in_rate) / out_rate;
    const int64_t rem = (j * in_rate) % out_rate;
    const double frac = static_cast<double>(rem) / static_cast<double>(out_rate);
    double acc = 0.0;
    if (tabled) {
      const double* w = table.data() + (rem / (out_rate / phases)) * width + reach;
      const int64_t lo = std::max<int64_t>(-reach, -whole), hi = std::min<int64_t>(reach, n_in - 1 - whole);
      for (int64_t r = lo; r <= hi; ++r) acc += static_cast<double>(in[static_cast<size_t>(whole + r)]) * w[r];
    } else {
      const double centre = static_cast<double>(whole) + frac;
      const auto first = static_cast<int64_t>(std::ceil(centre - half_width));
      const auto last = static_cast<int64_t>(std::floor(centre + half_width));
      for (int64_t k = std::max<int64_t>(first, 0); k <= std::min(last, n_in - 1); ++k) {
        const double d = static_cast<double>(k) - centre;
        acc += static_cast<double>(in[static_cast<size_t>(k)]) * cutoff * sinc(cutoff * d) * blackman(d / half_width);
      }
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
