// Morph target application (the glTF 2.0 morph target equation), fused over targets: the
// output is written once per block instead of once per target.
#include "body/morph.h"

#include <algorithm>
#include <cmath>

#include "body/skinning.h"  // SimdLevel: the kernels follow the same dispatch

#include "body/detail/simd.h"

namespace anima::body {

namespace {

constexpr float kMinWeight = 1e-6f;

constexpr std::size_t kMaxFusedTargets = 64;  // dense targets summed per pass over the output

struct DenseTerm {
  float weight;
  const float* deltas;  // n floats
};

#if defined(ANIMA_HAVE_AVX2)
// accumulate() below, for blocks of 2,048 floats (8 KB, stays in L1): the block is read from
// src, then updated in place by groups of 4 targets, each group streaming 4 contiguous 8 KB runs
// of deltas. Fewer concurrent streams than one chunk across all targets keep the L2 and L3
// prefetchers ahead (14 us instead of 17 us for 16 targets of 3,000 P+N vertices, which do not fit
// in L2). Returns the floats done (whole blocks).
ANIMA_AVX2 std::size_t accumulateAvx2(const float* src, const DenseTerm* terms, std::size_t count,
                                      float* out, std::size_t n) {
  constexpr std::size_t kBlock = 2048, kGroup = 4;
  std::size_t i0 = 0;
  for (; i0 + kBlock <= n; i0 += kBlock) {
    float* o = out + i0;
    std::size_t t = 0;
    do {
      const std::size_t g = std::min(kGroup, count - t);
      const float* in = t == 0 ? src + i0 : o;
      __m256 w[kGroup];
      const float* d[kGroup];
      for (std::size_t k = 0; k < g; ++k) {
        w[k] = _mm256_broadcast_ss(&terms[t + k].weight);
        d[k] = terms[t + k].deltas + i0;
      }
      for (std::size_t i = 0; i < kBlock; i += 16) {
        __m256 a0 = _mm256_loadu_ps(in + i), a1 = _mm256_loadu_ps(in + i + 8);
        for (std::size_t k = 0; k < g; ++k) {
          a0 = _mm256_fmadd_ps(w[k], _mm256_loadu_ps(d[k] + i), a0);
          a1 = _mm256_fmadd_ps(w[k], _mm256_loadu_ps(d[k] + i + 8), a1);
        }
        _mm256_storeu_ps(o + i, a0);
        _mm256_storeu_ps(o + i + 8, a1);
      }
      t += g;
    } while (t < count);
  }
  return i0;
}
#endif

// out[i] = src[i] + sum_t terms[t].weight * terms[t].deltas[i] for i < n floats. The sum over
// targets runs in registers for each chunk of 16 floats, so the output is written once (AVX2:
// blocked, see accumulateAvx2). src may be out.
void accumulate(const float* src, const DenseTerm* terms, std::size_t count, float* out, std::size_t n,
                SimdLevel level) {
  std::size_t i = 0;
#if defined(ANIMA_HAVE_AVX2)
  if (level == SimdLevel::kAvx2) i = accumulateAvx2(src, terms, count, out, n);
#endif
  (void)level;
#if defined(__SSE2__)
  for (; i + 16 <= n; i += 16) {
    __m128 a0 = _mm_loadu_ps(src + i), a1 = _mm_loadu_ps(src + i + 4);
    __m128 a2 = _mm_loadu_ps(src + i + 8), a3 = _mm_loadu_ps(src + i + 12);
    for (std::size_t t = 0; t < count; ++t) {
      const __m128 w = _mm_set1_ps(terms[t].weight);
      const float* d = terms[t].deltas + i;
      a0 = _mm_add_ps(a0, _mm_mul_ps(w, _mm_loadu_ps(d)));
      a1 = _mm_add_ps(a1, _mm_mul_ps(w, _mm_loadu_ps(d + 4)));
      a2 = _mm_add_ps(a2, _mm_mul_ps(w, _mm_loadu_ps(d + 8)));
      a3 = _mm_add_ps(a3, _mm_mul_ps(w, _mm_loadu_ps(d + 12)));
    }
    _mm_storeu_ps(out + i, a0);
    _mm_storeu_ps(out + i + 4, a1);
    _mm_storeu_ps(out + i + 8, a2);
    _mm_storeu_ps(out + i + 12, a3);
  }
#endif
  for (; i < n; ++i) {
    float a = src[i];
    for (std::size_t t = 0; t < count; ++t) a += terms[t].weight * terms[t].deltas[i];
    out[i] = a;
  }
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
  if (n == 0) return true;
  const bool normals = !base_normals.empty();
  const SimdLevel level = simdLevel();
  // Active dense targets, gathered once: (weight, position deltas, normal deltas or null).
  DenseTerm pos_terms[kMaxFusedTargets], nrm_terms[kMaxFusedTargets];
  std::size_t pos_count = 0, nrm_count = 0;
  std::size_t t = 0;
  bool first = true;
  while (true) {
    // Groups of up to kMaxFusedTargets targets: each group is one pass over the output.
    pos_count = nrm_count = 0;
    for (; t < targets.size() && pos_count < kMaxFusedTargets; ++t) {
      const MorphTargetView& target = targets[t];
      const float w = weights[t];
      if (!target.vertices.empty() || std::fabs(w) < kMinWeight) continue;
      pos_terms[pos_count++] = {w, &target.position_deltas[0].x};
      if (normals && !target.normal_deltas.empty()) nrm_terms[nrm_count++] = {w, &target.normal_deltas[0].x};
    }
    accumulate(first ? &base_positions[0].x : &out_positions[0].x, pos_terms, pos_count,
               &out_positions[0].x, n * 3, level);
    if (normals) {
      accumulate(first ? &base_normals[0].x : &out_normals[0].x, nrm_terms, nrm_count,
                 &out_normals[0].x, n * 3, level);
    }
    first = false;
    if (t >= targets.size()) break;
  }
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const MorphTargetView& target = targets[k];
    const float w = weights[k];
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

namespace anima::body {

namespace {

constexpr float kMaxUnit = 32767.0f;
constexpr float kMaxWeightUnit = 16383.0f;  // |c q| <= 2^29, a pair's sum <= 2^30: no overflow

float quantizeAttribute(std::span<const MorphTargetView> targets, std::size_t n, bool normals,
                        std::vector<std::int16_t>& out, std::vector<float>& steps) {
  const std::size_t m = n * 3;
  const std::size_t pairs = (targets.size() + 1) / 2;
  out.assign(pairs * m * 2, 0);
  steps.assign(targets.size(), 0.0f);
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const float* d = normals ? &targets[t].normal_deltas[0].x : &targets[t].position_deltas[0].x;
    float max_abs = 0.0f;
    for (std::size_t i = 0; i < m; ++i) {
      if (!std::isfinite(d[i])) return -1.0f;
      max_abs = std::max(max_abs, std::fabs(d[i]));
    }
    if (!(max_abs > 0.0f)) continue;  // all zero: step 0, so it never scales a pair's weights
    const float step = max_abs / kMaxUnit;
    steps[t] = step;
    std::int16_t* q = out.data() + (t / 2) * m * 2 + (t & 1);
    for (std::size_t i = 0; i < m; ++i) {
      q[i * 2] = static_cast<std::int16_t>(std::lrint(glm::clamp(d[i] / step, -kMaxUnit, kMaxUnit)));
    }
  }
  return 0.0f;
}

struct PairTerm {
#if defined(__SSE2__)
  __m128i c4;  // c[0] | c[1] << 16 in every lane (pmaddwd operand)
  __m128 scale4;
#endif
  const std::int16_t* data;  // 2 * n int16, interleaved
  std::int16_t c[2];         // quantised weights
  float scale;               // one weight unit, as a multiple of a delta unit x its step
};

#if defined(ANIMA_HAVE_AVX2)
// AVX2 form of accumulatePairs: vpmaddwd on sixteen int16 (eight pairs) at a time, FMA into eight
// float lanes, 64 floats per chunk. Returns how many floats it did (a multiple of 64).
ANIMA_AVX2 std::size_t accumulatePairsAvx2(const float* src, const PairTerm* terms, std::size_t count,
                                           float* out, std::size_t n) {
  std::size_t i = 0;
  for (; i + 64 <= n; i += 64) {
    __m256 a[8];
    for (int k = 0; k < 8; ++k) a[k] = _mm256_loadu_ps(src + i + 8 * k);
    for (std::size_t p = 0; p < count; ++p) {
      const PairTerm& t = terms[p];
      const __m256i c8 = _mm256_set1_epi32(static_cast<int>(static_cast<std::uint16_t>(t.c[0]) |
                                                            (static_cast<std::uint32_t>(static_cast<std::uint16_t>(t.c[1])) << 16)));
      const __m256 scale8 = _mm256_set1_ps(t.scale);
      const __m256i* q = reinterpret_cast<const __m256i*>(t.data + i * 2);
      for (int k = 0; k < 8; ++k)
        a[k] = _mm256_fmadd_ps(scale8, _mm256_cvtepi32_ps(_mm256_madd_epi16(_mm256_loadu_si256(q + k), c8)), a[k]);
    }
    for (int k = 0; k < 8; ++k) _mm256_storeu_ps(out + i + 8 * k, a[k]);
  }
  return i;
}
#endif

// out[i] = src[i] + sum_p scale_p * (c0 q0[i] + c1 q1[i]) for i < n floats: the sum over pairs
// runs in registers for each chunk of 32 floats (64 with AVX2), so the output is written once.
void accumulatePairs(const float* src, const PairTerm* terms, std::size_t count, float* out,
                     std::size_t n) {
  std::size_t i = 0;
#if defined(ANIMA_HAVE_AVX2)
  if (simdLevel() == SimdLevel::kAvx2) i = accumulatePairsAvx2(src, terms, count, out, n);
#endif
#if defined(__SSE2__)
  for (; i + 32 <= n; i += 32) {
    __m128 a[8];
    for (int k = 0; k < 8; ++k) a[k] = _mm_loadu_ps(src + i + 4 * k);
    for (std::size_t p = 0; p < count; ++p) {
      const PairTerm& t = terms[p];
      const __m128i* q = reinterpret_cast<const __m128i*>(t.data + i * 2);
      for (int k = 0; k < 8; ++k) {
        a[k] = _mm_add_ps(a[k], _mm_mul_ps(t.scale4, _mm_cvtepi32_ps(_mm_madd_epi16(_mm_loadu_si128(q + k), t.c4))));
      }
    }
    for (int k = 0; k < 8; ++k) _mm_storeu_ps(out + i + 4 * k, a[k]);
  }
#endif
  for (; i < n; ++i) {
    float a = src[i];
    for (std::size_t p = 0; p < count; ++p) {
      const PairTerm& t = terms[p];
      a += t.scale * static_cast<float>(static_cast<int>(t.c[0]) * t.data[i * 2] +
                                        static_cast<int>(t.c[1]) * t.data[i * 2 + 1]);
    }
    out[i] = a;
  }
}

// Pair terms for the active targets of one attribute.
std::size_t pairTerms(const std::vector<std::int16_t>& data, const std::vector<float>& steps,
                      std::span<const float> weights, std::size_t n, PairTerm* out) {
  const std::size_t m = n * 3;
  std::size_t count = 0;
  for (std::size_t t = 0; t < weights.size(); t += 2) {
    const float a0 = std::fabs(weights[t]) < kMinWeight ? 0.0f : weights[t] * steps[t];
    const float a1 = t + 1 >= weights.size() || std::fabs(weights[t + 1]) < kMinWeight
                         ? 0.0f
                         : weights[t + 1] * steps[t + 1];
    const float amax = std::max(std::fabs(a0), std::fabs(a1));
    if (!(amax > 0.0f)) continue;
    const float unit = amax / kMaxWeightUnit;
    PairTerm& p = out[count++];
    p.data = data.data() + (t / 2) * m * 2;
    p.c[0] = static_cast<std::int16_t>(std::lrint(a0 / unit));
    p.c[1] = static_cast<std::int16_t>(std::lrint(a1 / unit));
    p.scale = unit;
#if defined(__SSE2__)
    p.c4 = _mm_set1_epi32(static_cast<int>(static_cast<std::uint16_t>(p.c[0]) |
                                           (static_cast<std::uint32_t>(static_cast<std::uint16_t>(p.c[1])) << 16)));
    p.scale4 = _mm_set1_ps(unit);
#endif
  }
  return count;
}

}  // namespace

bool quantizeMorphTargets(std::span<const MorphTargetView> targets, std::size_t vertex_count,
                          QuantizedMorphTargets& out) {
  out = QuantizedMorphTargets{};
  std::size_t with_normals = 0;
  for (const MorphTargetView& t : targets) {
    if (!t.vertices.empty() || t.position_deltas.size() != vertex_count) return false;
    if (!t.normal_deltas.empty() && t.normal_deltas.size() != vertex_count) return false;
    with_normals += !t.normal_deltas.empty();
  }
  if (with_normals != 0 && with_normals != targets.size()) return false;
  out.vertex_count = vertex_count;
  out.target_count = targets.size();
  out.has_normals = with_normals != 0 && vertex_count > 0;
  if (targets.empty() || vertex_count == 0) return true;
  if (quantizeAttribute(targets, vertex_count, false, out.positions, out.position_step) < 0.0f) return false;
  if (out.has_normals &&
      quantizeAttribute(targets, vertex_count, true, out.normals, out.normal_step) < 0.0f) {
    return false;
  }
  return true;
}

bool QuantizedMorphJob::validate() const {
  if (targets == nullptr) return false;
  const std::size_t n = targets->vertex_count;
  if (base_positions.size() != n || out_positions.size() != n) return false;
  if (!base_normals.empty() && base_normals.size() != n) return false;
  if (out_normals.size() != base_normals.size()) return false;
  if (weights.size() != targets->target_count || targets->target_count > 2 * kMaxFusedTargets) return false;
  return std::all_of(weights.begin(), weights.end(), [](float w) { return std::isfinite(w); });
}

bool QuantizedMorphJob::run() const {
  if (!validate()) return false;
  const std::size_t n = targets->vertex_count;
  if (n == 0) return true;
  PairTerm terms[kMaxFusedTargets];
  const std::size_t m = n * 3;
  std::size_t count = targets->target_count == 0
                          ? 0
                          : pairTerms(targets->positions, targets->position_step, weights, n, terms);
  accumulatePairs(&base_positions[0].x, terms, count, &out_positions[0].x, m);
  if (!base_normals.empty()) {
    count = targets->has_normals ? pairTerms(targets->normals, targets->normal_step, weights, n, terms) : 0;
    accumulatePairs(&base_normals[0].x, terms, count, &out_normals[0].x, m);
  }
  return true;
}

}  // namespace anima::body
