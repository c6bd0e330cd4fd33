// Morph target application (the glTF 2.0 morph target equation), fused over targets: the
// output is written once per block instead of once per target.
#include "body/morph.h"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace anima::body {

namespace {

constexpr float kMinWeight = 1e-6f;
constexpr std::size_t kBlockVertices = 256;  // 3 KB of output floats per attribute

// dst[i] += w * src[i] for i < n floats.
inline void axpy(float* dst, const float* src, float w, std::size_t n) {
  std::size_t i = 0;
#if defined(__SSE2__)
  const __m128 wv = _mm_set1_ps(w);
  for (; i + 8 <= n; i += 8) {
    __m128 a = _mm_loadu_ps(dst + i), b = _mm_loadu_ps(dst + i + 4);
#if defined(__FMA__)
    a = _mm_fmadd_ps(wv, _mm_loadu_ps(src + i), a);
    b = _mm_fmadd_ps(wv, _mm_loadu_ps(src + i + 4), b);
#else
    a = _mm_add_ps(a, _mm_mul_ps(wv, _mm_loadu_ps(src + i)));
    b = _mm_add_ps(b, _mm_mul_ps(wv, _mm_loadu_ps(src + i + 4)));
#endif
    _mm_storeu_ps(dst + i, a);
    _mm_storeu_ps(dst + i + 4, b);
  }
#endif
  for (; i < n; ++i) dst[i] += w * src[i];
}

bool validTarget(const MorphTargetView& t, std::size_t n) {
  const std::size_t m = t.position_deltas.size();
  if (!t.normal_deltas.empty() && t.normal_deltas.size() != m) return false;
  if (t.vertices.empty()) return m == n;
  if (t.vertices.size() != m) return false;
  return std::all_of(t.vertices.begin(), t.vertices.end(), [n](std::uint32_t v) { return v < n; });
}

}  // namespace

bool MorphJob::validate() const {
  const std::size_t n = base_positions.size();
  if (out_positions.size() != n) return false;
  if (!base_normals.empty() && base_normals.size() != n) return false;
  if (out_normals.size() != base_normals.size()) return false;
  if (weights.size() != targets.size()) return false;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    if (!std::isfinite(weights[t])) return false;
    if (!validTarget(targets[t], n)) return false;
  }
  return true;
}

bool MorphJob::run() const {
  if (!validate()) return false;
  const std::size_t n = base_positions.size();
  const bool normals = !base_normals.empty();
  for (std::size_t b = 0; b < n; b += kBlockVertices) {
    const std::size_t count = std::min(kBlockVertices, n - b);
    std::copy_n(base_positions.begin() + static_cast<std::ptrdiff_t>(b), count,
                out_positions.begin() + static_cast<std::ptrdiff_t>(b));
    if (normals) {
      std::copy_n(base_normals.begin() + static_cast<std::ptrdiff_t>(b), count,
                  out_normals.begin() + static_cast<std::ptrdiff_t>(b));
    }
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const MorphTargetView& target = targets[t];
      const float w = weights[t];
      if (!target.vertices.empty() || std::fabs(w) < kMinWeight) continue;
      axpy(&out_positions[b].x, &target.position_deltas[b].x, w, count * 3);
      if (normals && !target.normal_deltas.empty()) {
        axpy(&out_normals[b].x, &target.normal_deltas[b].x, w, count * 3);
      }
    }
  }
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const MorphTargetView& target = targets[t];
    const float w = weights[t];
    if (target.vertices.empty() || std::fabs(w) < kMinWeight) continue;
    for (std::size_t i = 0; i < target.vertices.size(); ++i) {
      out_positions[target.vertices[i]] += target.position_deltas[i] * w;
    }
    if (normals && !target.normal_deltas.empty()) {
      for (std::size_t i = 0; i < target.vertices.size(); ++i) {
        out_normals[target.vertices[i]] += target.normal_deltas[i] * w;
      }
    }
  }
  return true;
}

}  // namespace anima::body
