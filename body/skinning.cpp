// CPU skinning kernels.
// LBS: Magnenat-Thalmann et al. 1988 "joint-dependent local deformations" / the standard
// "smooth skinning"; per vertex the influence matrices are blended column by column in SIMD
// registers (as in ozz-animation's SkinningJob), then applied to position and normal.
// DQS: Kavan, Collins, Zara, O'Sullivan 2008, "Geometric skinning with approximate dual
// quaternion blending" (ACM TOG 27(4) 105): blend dual quaternions with the sign of the first
// influence, normalise, apply. Four vertices per SIMD register (structure of arrays), with the
// joints' dual quaternions gathered and transposed; the AVX2 kernels run eight.
#include "body/skinning.h"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "body/detail/simd.h"
#include "body/detail/testing.h"

namespace anima::body {

static_assert(sizeof(DualQuat) == 8 * sizeof(float), "DualQuat must be 8 packed floats");
static_assert(sizeof(glm::mat4) == 16 * sizeof(float), "mat4 must be 16 packed floats");
static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "vec3 must be 3 packed floats");

bool validateInfluences(std::span<const std::uint16_t> joint_indices, int joint_count) {
  for (std::uint16_t j : joint_indices) {
    if (j >= joint_count) return false;
  }
  return true;
}

bool skinningMatrices(std::span<const glm::mat4> model, std::span<const int> joints,
                      std::span<const glm::mat4> inverse_bind, std::span<glm::mat4> out) {
  if (joints.size() != inverse_bind.size() || out.size() != joints.size()) return false;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i] < 0 || static_cast<std::size_t>(joints[i]) >= model.size()) return false;
    out[i] = model[static_cast<std::size_t>(joints[i])] * inverse_bind[i];
  }
  return true;
}

namespace {

struct SimdState {
  SimdLevel levels[3] = {};
  std::size_t count = 0;
  std::atomic<SimdLevel> active{SimdLevel::kScalar};
  SimdState() {
#if defined(__SSE2__)
    levels[count++] = SimdLevel::kSse2;
#else
    levels[count++] = SimdLevel::kScalar;
#endif
#if defined(ANIMA_HAVE_AVX2)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) levels[count++] = SimdLevel::kAvx2;
#endif
    SimdLevel chosen = levels[count - 1];
    const char* env = std::getenv("ANIMA_SIMD");
    if (env != nullptr && std::strcmp(env, "sse2") == 0 && levels[0] == SimdLevel::kSse2) {
      chosen = SimdLevel::kSse2;
    }
    active.store(chosen, std::memory_order_relaxed);
  }
};

SimdState& simdState() {
  static SimdState state;  // thread-safe one-time detection
  return state;
}

}  // namespace

SimdLevel simdLevel() { return simdState().active.load(std::memory_order_relaxed); }

const char* simdLevelName(SimdLevel level) {
  switch (level) {
    case SimdLevel::kScalar: return "scalar";
    case SimdLevel::kSse2: return "sse2";
    case SimdLevel::kAvx2: return "avx2";
  }
  return "unknown";
}

std::span<const SimdLevel> availableSimdLevels() {
  const SimdState& s = simdState();
  return {s.levels, s.count};
}

bool detail::setSimdLevel(SimdLevel level) {
  for (SimdLevel l : availableSimdLevels()) {
    if (l == level) {
      simdState().active.store(level, std::memory_order_relaxed);
      return true;
    }
  }
  return false;
}

namespace {

template <class Job>
bool validateSkinning(const Job& j, std::size_t joint_count) {
  const std::size_t n = j.positions.size();
  const std::size_t k = static_cast<std::size_t>(j.influences);
  return j.influences >= 1 && j.influences <= kMaxSkinInfluences && joint_count > 0 &&
         j.joint_indices.size() == n * k && j.joint_weights.size() == n * k &&
         j.out_positions.size() == n && (j.normals.empty() || j.normals.size() == n) &&
         j.out_normals.size() == j.normals.size();
}

// Scalar reference for one vertex (tails and non-SIMD builds).
void dqsVertex(const DualQuat* dqs, const std::uint16_t* ji, const float* jw, int n,
               const glm::vec3& p, const glm::vec3* nrm, glm::vec3& out_p, glm::vec3* out_n) {
  const DualQuat& first = dqs[ji[0]];
  DualQuat b = first * jw[0];
  for (int k = 1; k < n; ++k) {
    const DualQuat& q = dqs[ji[k]];
    const float w = glm::dot(q.real, first.real) < 0.0f ? -jw[k] : jw[k];
    b = b + q * w;
  }
  b = normalize(b);
  out_p = transformPoint(b, p);
  if (nrm != nullptr) *out_n = transformVector(b, *nrm);
}

#if defined(__SSE2__)

inline __m128 madd(__m128 a, __m128 b, __m128 c) {
#if defined(__FMA__)
  return _mm_fmadd_ps(a, b, c);
#else
  return _mm_add_ps(_mm_mul_ps(a, b), c);
#endif
}

// Stores x, y, z of r at dst; `spill` allows writing 4 floats (the 4th lands in the next vertex,
// which is written afterwards).
inline void store3(float* dst, __m128 r, bool spill) {
  if (spill) {
    _mm_storeu_ps(dst, r);
  } else {
    _mm_storel_pi(reinterpret_cast<__m64*>(dst), r);
    _mm_store_ss(dst + 2, _mm_movehl_ps(r, r));
  }
}

template <int N, bool kNormals>
void lbsKernel(const float* mats, const std::uint16_t* idx, const float* w, const float* pos,
               const float* nrm, float* opos, float* onrm, std::size_t count) {
  for (std::size_t v = 0; v < count; ++v) {
    const std::uint16_t* ji = idx + v * N;
    const float* jw = w + v * N;
    const float* m = mats + std::size_t{ji[0]} * 16;
    __m128 wk = _mm_set1_ps(jw[0]);
    __m128 c0 = _mm_mul_ps(_mm_loadu_ps(m), wk);
    __m128 c1 = _mm_mul_ps(_mm_loadu_ps(m + 4), wk);
    __m128 c2 = _mm_mul_ps(_mm_loadu_ps(m + 8), wk);
    __m128 c3 = _mm_mul_ps(_mm_loadu_ps(m + 12), wk);
    for (int k = 1; k < N; ++k) {
      m = mats + std::size_t{ji[k]} * 16;
      wk = _mm_set1_ps(jw[k]);
      c0 = madd(_mm_loadu_ps(m), wk, c0);
      c1 = madd(_mm_loadu_ps(m + 4), wk, c1);
      c2 = madd(_mm_loadu_ps(m + 8), wk, c2);
      c3 = madd(_mm_loadu_ps(m + 12), wk, c3);
    }
    const bool spill = v + 1 < count;
    const float* p = pos + v * 3;
    const __m128 rp = madd(c0, _mm_set1_ps(p[0]), madd(c1, _mm_set1_ps(p[1]), madd(c2, _mm_set1_ps(p[2]), c3)));
    store3(opos + v * 3, rp, spill);
    if constexpr (kNormals) {
      const float* q = nrm + v * 3;
      const __m128 rn = madd(c0, _mm_set1_ps(q[0]), madd(c1, _mm_set1_ps(q[1]), _mm_mul_ps(c2, _mm_set1_ps(q[2]))));
      store3(onrm + v * 3, rn, spill);
    }
  }
}

// 4 packed vec3 (12 floats) <-> x, y, z registers.
inline void loadSoa(const float* src, __m128& x, __m128& y, __m128& z) {
  const __m128 a = _mm_loadu_ps(src), b = _mm_loadu_ps(src + 4), c = _mm_loadu_ps(src + 8);
  const __m128 t = _mm_shuffle_ps(b, c, _MM_SHUFFLE(1, 0, 2, 2));
  x = _mm_shuffle_ps(a, t, _MM_SHUFFLE(3, 0, 3, 0));
  y = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 1, 1)),
                     _mm_shuffle_ps(b, c, _MM_SHUFFLE(2, 2, 3, 3)), _MM_SHUFFLE(2, 0, 2, 0));
  z = _mm_shuffle_ps(_mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 1, 2, 2)),
                     _mm_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 0, 0)), _MM_SHUFFLE(2, 0, 2, 0));
}

inline void storeSoa(float* dst, __m128 x, __m128 y, __m128 z) {
  const __m128 a = _mm_shuffle_ps(_mm_shuffle_ps(x, y, _MM_SHUFFLE(1, 0, 1, 0)),
                                  _mm_shuffle_ps(z, x, _MM_SHUFFLE(1, 1, 0, 0)), _MM_SHUFFLE(2, 0, 2, 0));
  const __m128 b = _mm_shuffle_ps(_mm_shuffle_ps(y, z, _MM_SHUFFLE(1, 1, 1, 1)),
                                  _mm_shuffle_ps(x, y, _MM_SHUFFLE(2, 2, 2, 2)), _MM_SHUFFLE(2, 0, 2, 0));
  const __m128 c = _mm_shuffle_ps(_mm_shuffle_ps(z, x, _MM_SHUFFLE(3, 3, 2, 2)),
                                  _mm_shuffle_ps(y, z, _MM_SHUFFLE(3, 3, 3, 3)), _MM_SHUFFLE(2, 0, 2, 0));
  _mm_storeu_ps(dst, a);
  _mm_storeu_ps(dst + 4, b);
  _mm_storeu_ps(dst + 8, c);
}

// Weights of influence k for the 4 vertices of a group (weights are vertex-major, N per vertex).
template <int N>
inline void loadGroupWeights(const float* jw, __m128* out) {
  if constexpr (N == 4) {
    __m128 a = _mm_loadu_ps(jw), b = _mm_loadu_ps(jw + 4), c = _mm_loadu_ps(jw + 8), d = _mm_loadu_ps(jw + 12);
    _MM_TRANSPOSE4_PS(a, b, c, d);
    out[0] = a; out[1] = b; out[2] = c; out[3] = d;
  } else {
    for (int k = 0; k < N; ++k) out[k] = _mm_setr_ps(jw[k], jw[N + k], jw[2 * N + k], jw[3 * N + k]);
  }
}

// Four vertices per group, one per lane. The blended dual quaternion (r, d) is not normalised:
// a point maps to p + s r x (r x p + rw p) + s (rw d - dw r + r x d) with s = 2 / |r|^2, which is
// the rigid transform of (r, d) / |r| (one division per group, no square root).
// The work runs in two loops over batches of groups (blend into a small L1 buffer, then
// transform): each loop body is short enough for the out-of-order window to overlap several
// groups, where one long body (gather, transpose, blend, divide, transform) ran one group at a time.
struct DqsGroup {
  __m128 r[4], d[4], s;
};

template <int N>
inline void dqsBlendGroup(const float* dqs, const std::uint16_t* ji, const float* jw, DqsGroup& out) {
  const __m128 sign_bit = _mm_set1_ps(-0.0f);
  const __m128 zero = _mm_setzero_ps();
  __m128 wks[N];
  loadGroupWeights<N>(jw, wks);
  // Real parts first (they decide the signs, relative to the first influence), then the dual
  // parts with the signed weights: the live registers stay within the 16 of SSE2.
  __m128 rx, ry, rz, rw, fx, fy, fz, fw;
  {
    fx = _mm_loadu_ps(dqs + std::size_t{ji[0]} * 8);
    fy = _mm_loadu_ps(dqs + std::size_t{ji[N]} * 8);
    fz = _mm_loadu_ps(dqs + std::size_t{ji[2 * N]} * 8);
    fw = _mm_loadu_ps(dqs + std::size_t{ji[3 * N]} * 8);
    _MM_TRANSPOSE4_PS(fx, fy, fz, fw);
    rx = _mm_mul_ps(fx, wks[0]); ry = _mm_mul_ps(fy, wks[0]); rz = _mm_mul_ps(fz, wks[0]); rw = _mm_mul_ps(fw, wks[0]);
  }
  for (int k = 1; k < N; ++k) {
    __m128 ax = _mm_loadu_ps(dqs + std::size_t{ji[k]} * 8);
    __m128 ay = _mm_loadu_ps(dqs + std::size_t{ji[N + k]} * 8);
    __m128 az = _mm_loadu_ps(dqs + std::size_t{ji[2 * N + k]} * 8);
    __m128 aw = _mm_loadu_ps(dqs + std::size_t{ji[3 * N + k]} * 8);
    _MM_TRANSPOSE4_PS(ax, ay, az, aw);
    const __m128 dot = _mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, fx), _mm_mul_ps(ay, fy)),
                                  _mm_add_ps(_mm_mul_ps(az, fz), _mm_mul_ps(aw, fw)));
    const __m128 wk = _mm_xor_ps(wks[k], _mm_and_ps(_mm_cmplt_ps(dot, zero), sign_bit));
    wks[k] = wk;
    rx = madd(ax, wk, rx); ry = madd(ay, wk, ry); rz = madd(az, wk, rz); rw = madd(aw, wk, rw);
  }
  __m128 dx = zero, dy = zero, dz = zero, dw = zero;
  for (int k = 0; k < N; ++k) {
    __m128 bx = _mm_loadu_ps(dqs + std::size_t{ji[k]} * 8 + 4);
    __m128 by = _mm_loadu_ps(dqs + std::size_t{ji[N + k]} * 8 + 4);
    __m128 bz = _mm_loadu_ps(dqs + std::size_t{ji[2 * N + k]} * 8 + 4);
    __m128 bw = _mm_loadu_ps(dqs + std::size_t{ji[3 * N + k]} * 8 + 4);
    _MM_TRANSPOSE4_PS(bx, by, bz, bw);
    const __m128 wk = wks[k];
    dx = madd(bx, wk, dx); dy = madd(by, wk, dy); dz = madd(bz, wk, dz); dw = madd(bw, wk, dw);
  }
  // s = 2 / |r|^2, guarded against zero (the result stays finite).
  const __m128 len2 = _mm_max_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(rx, rx), _mm_mul_ps(ry, ry)),
                                            _mm_add_ps(_mm_mul_ps(rz, rz), _mm_mul_ps(rw, rw))),
                                 _mm_set1_ps(1e-30f));
  out.s = _mm_div_ps(_mm_set1_ps(2.0f), len2);
  out.r[0] = rx; out.r[1] = ry; out.r[2] = rz; out.r[3] = rw;
  out.d[0] = dx; out.d[1] = dy; out.d[2] = dz; out.d[3] = dw;
}

template <bool kNormals>
inline void dqsTransformGroup(const DqsGroup& q, const float* pos, const float* nrm, float* opos,
                              float* onrm) {
  const __m128 rx = q.r[0], ry = q.r[1], rz = q.r[2], rw = q.r[3];
  const __m128 dx = q.d[0], dy = q.d[1], dz = q.d[2], dw = q.d[3];
  const __m128 s = q.s;
  // Translation: s (rw d - dw r + r x d).
  const __m128 tx = _mm_mul_ps(s, _mm_add_ps(_mm_sub_ps(_mm_mul_ps(rw, dx), _mm_mul_ps(dw, rx)),
                                             _mm_sub_ps(_mm_mul_ps(ry, dz), _mm_mul_ps(rz, dy))));
  const __m128 ty = _mm_mul_ps(s, _mm_add_ps(_mm_sub_ps(_mm_mul_ps(rw, dy), _mm_mul_ps(dw, ry)),
                                             _mm_sub_ps(_mm_mul_ps(rz, dx), _mm_mul_ps(rx, dz))));
  const __m128 tz = _mm_mul_ps(s, _mm_add_ps(_mm_sub_ps(_mm_mul_ps(rw, dz), _mm_mul_ps(dw, rz)),
                                             _mm_sub_ps(_mm_mul_ps(rx, dy), _mm_mul_ps(ry, dx))));
  // v' = v + s r x (r x v + rw v).
  auto rotate = [&](__m128 vx, __m128 vy, __m128 vz, __m128& ox, __m128& oy, __m128& oz) {
    const __m128 cx = madd(rw, vx, _mm_sub_ps(_mm_mul_ps(ry, vz), _mm_mul_ps(rz, vy)));
    const __m128 cy = madd(rw, vy, _mm_sub_ps(_mm_mul_ps(rz, vx), _mm_mul_ps(rx, vz)));
    const __m128 cz = madd(rw, vz, _mm_sub_ps(_mm_mul_ps(rx, vy), _mm_mul_ps(ry, vx)));
    ox = madd(s, _mm_sub_ps(_mm_mul_ps(ry, cz), _mm_mul_ps(rz, cy)), vx);
    oy = madd(s, _mm_sub_ps(_mm_mul_ps(rz, cx), _mm_mul_ps(rx, cz)), vy);
    oz = madd(s, _mm_sub_ps(_mm_mul_ps(rx, cy), _mm_mul_ps(ry, cx)), vz);
  };
  __m128 px, py, pz, ox, oy, oz;
  loadSoa(pos, px, py, pz);
  rotate(px, py, pz, ox, oy, oz);
  storeSoa(opos, _mm_add_ps(ox, tx), _mm_add_ps(oy, ty), _mm_add_ps(oz, tz));
  if constexpr (kNormals) {
    loadSoa(nrm, px, py, pz);
    rotate(px, py, pz, ox, oy, oz);
    storeSoa(onrm, ox, oy, oz);
  }
}

template <int N, bool kNormals>
void dqsKernel(const float* dqs, const std::uint16_t* idx, const float* w, const float* pos,
               const float* nrm, float* opos, float* onrm, std::size_t groups) {
  constexpr std::size_t kBatch = 8;  // groups per batch: 32 vertices, 2.3 KB of blended values
  DqsGroup batch[kBatch];
  for (std::size_t g0 = 0; g0 < groups; g0 += kBatch) {
    const std::size_t count = groups - g0 < kBatch ? groups - g0 : kBatch;
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t g = g0 + i;
      dqsBlendGroup<N>(dqs, idx + g * 4 * N, w + g * 4 * N, batch[i]);
    }
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t g = g0 + i;
      dqsTransformGroup<kNormals>(batch[i], pos + g * 12, kNormals ? nrm + g * 12 : nullptr,
                                  opos + g * 12, kNormals ? onrm + g * 12 : nullptr);
    }
  }
}

#endif  // __SSE2__

#if defined(ANIMA_HAVE_AVX2)

// ---- AVX2 + FMA kernels (8 lanes). Same algorithms as the SSE2 ones above. ----

// [lo | hi] from two unaligned 4-float loads.
ANIMA_AVX2 inline __m256 load2x4(const float* lo, const float* hi) {
  return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(lo)), _mm_loadu_ps(hi), 1);
}

// LBS: two matrix columns per register, one vertex per iteration; the transformed vector is the
// sum of the two halves of ca * va + cb * vb. Matrices 32-byte aligned: ca = [c0 | c1], cb =
// [c2 | c3], va = [x | y], vb = [z | w]. At 16 mod 32 bytes (std::vector of mat4 with malloc's
// 16-byte alignment) the load of [c2 | c3] would split a cache line every other matrix, so the
// halves are paired as ca = [c1 | c2] (aligned) and cb = [c0 | c3], va = [y | z], vb = [x | w].
template <int N, bool kNormals, bool kShifted>
ANIMA_AVX2 void lbsKernelAvx2(const float* mats, const std::uint16_t* idx, const float* w,
                              const float* pos, const float* nrm, float* opos, float* onrm,
                              std::size_t count) {
  const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps();
  constexpr int kA0 = kShifted ? 1 : 0, kA1 = kShifted ? 2 : 1, kB0 = kShifted ? 0 : 2;
  for (std::size_t v = 0; v < count; ++v) {
    const std::uint16_t* ji = idx + v * N;
    const float* jw = w + v * N;
    __m256 ca = zero, cb = zero;
    for (int k = 0; k < N; ++k) {
      const float* m = mats + std::size_t{ji[k]} * 16;
      const __m256 wk = _mm256_broadcast_ss(jw + k);
      const __m256 a = _mm256_loadu_ps(m + 4 * kA0);
      const __m256 b = kShifted ? load2x4(m, m + 12) : _mm256_loadu_ps(m + 8);
      ca = k == 0 ? _mm256_mul_ps(a, wk) : _mm256_fmadd_ps(a, wk, ca);
      cb = k == 0 ? _mm256_mul_ps(b, wk) : _mm256_fmadd_ps(b, wk, cb);
    }
    const bool spill = v + 1 < count;
    const float* p = pos + v * 3;
    const __m256 pa = _mm256_blend_ps(_mm256_broadcast_ss(p + kA0), _mm256_broadcast_ss(p + kA1), 0xF0);
    const __m256 pb = _mm256_blend_ps(_mm256_broadcast_ss(p + kB0), one, 0xF0);
    const __m256 tp = _mm256_fmadd_ps(cb, pb, _mm256_mul_ps(ca, pa));
    store3(opos + v * 3, _mm_add_ps(_mm256_castps256_ps128(tp), _mm256_extractf128_ps(tp, 1)), spill);
    if constexpr (kNormals) {
      const float* q = nrm + v * 3;
      const __m256 na = _mm256_blend_ps(_mm256_broadcast_ss(q + kA0), _mm256_broadcast_ss(q + kA1), 0xF0);
      const __m256 nb = _mm256_blend_ps(_mm256_broadcast_ss(q + kB0), zero, 0xF0);
      const __m256 tn = _mm256_fmadd_ps(cb, nb, _mm256_mul_ps(ca, na));
      store3(onrm + v * 3, _mm_add_ps(_mm256_castps256_ps128(tn), _mm256_extractf128_ps(tn, 1)), spill);
    }
  }
}

template <int N, bool kShifted>
ANIMA_AVX2 void lbsAvx2(const float* mats, const std::uint16_t* idx, const float* w,
                        const float* pos, const float* nrm, float* opos, float* onrm, std::size_t n) {
  if (nrm == nullptr) {
    lbsKernelAvx2<N, false, kShifted>(mats, idx, w, pos, nullptr, opos, nullptr, n);
  } else {
    lbsKernelAvx2<N, true, kShifted>(mats, idx, w, pos, nrm, opos, onrm, n);
  }
}

// 4x4 transpose inside each 128-bit half.
ANIMA_AVX2 inline void transpose4x2(__m256& a, __m256& b, __m256& c, __m256& d) {
  const __m256 t0 = _mm256_unpacklo_ps(a, b), t1 = _mm256_unpacklo_ps(c, d);
  const __m256 t2 = _mm256_unpackhi_ps(a, b), t3 = _mm256_unpackhi_ps(c, d);
  a = _mm256_shuffle_ps(t0, t1, _MM_SHUFFLE(1, 0, 1, 0));
  b = _mm256_shuffle_ps(t0, t1, _MM_SHUFFLE(3, 2, 3, 2));
  c = _mm256_shuffle_ps(t2, t3, _MM_SHUFFLE(1, 0, 1, 0));
  d = _mm256_shuffle_ps(t2, t3, _MM_SHUFFLE(3, 2, 3, 2));
}

// 8 packed vec3 (24 floats) <-> x, y, z registers: vertices 0-3 in the low half, 4-7 in the high
// half, each half shuffled as loadSoa / storeSoa do.
ANIMA_AVX2 inline void loadSoa8(const float* src, __m256& x, __m256& y, __m256& z) {
  const __m256 a = load2x4(src, src + 12), b = load2x4(src + 4, src + 16), c = load2x4(src + 8, src + 20);
  const __m256 t = _mm256_shuffle_ps(b, c, _MM_SHUFFLE(1, 0, 2, 2));
  x = _mm256_shuffle_ps(a, t, _MM_SHUFFLE(3, 0, 3, 0));
  y = _mm256_shuffle_ps(_mm256_shuffle_ps(a, b, _MM_SHUFFLE(0, 0, 1, 1)),
                        _mm256_shuffle_ps(b, c, _MM_SHUFFLE(2, 2, 3, 3)), _MM_SHUFFLE(2, 0, 2, 0));
  z = _mm256_shuffle_ps(_mm256_shuffle_ps(a, b, _MM_SHUFFLE(1, 1, 2, 2)),
                        _mm256_shuffle_ps(c, c, _MM_SHUFFLE(3, 3, 0, 0)), _MM_SHUFFLE(2, 0, 2, 0));
}

ANIMA_AVX2 inline void storeSoa8(float* dst, __m256 x, __m256 y, __m256 z) {
  const __m256 a = _mm256_shuffle_ps(_mm256_shuffle_ps(x, y, _MM_SHUFFLE(1, 0, 1, 0)),
                                     _mm256_shuffle_ps(z, x, _MM_SHUFFLE(1, 1, 0, 0)), _MM_SHUFFLE(2, 0, 2, 0));
  const __m256 b = _mm256_shuffle_ps(_mm256_shuffle_ps(y, z, _MM_SHUFFLE(1, 1, 1, 1)),
                                     _mm256_shuffle_ps(x, y, _MM_SHUFFLE(2, 2, 2, 2)), _MM_SHUFFLE(2, 0, 2, 0));
  const __m256 c = _mm256_shuffle_ps(_mm256_shuffle_ps(z, x, _MM_SHUFFLE(3, 3, 2, 2)),
                                     _mm256_shuffle_ps(y, z, _MM_SHUFFLE(3, 3, 3, 3)), _MM_SHUFFLE(2, 0, 2, 0));
  _mm_storeu_ps(dst, _mm256_castps256_ps128(a));
  _mm_storeu_ps(dst + 4, _mm256_castps256_ps128(b));
  _mm_storeu_ps(dst + 8, _mm256_castps256_ps128(c));
  _mm_storeu_ps(dst + 12, _mm256_extractf128_ps(a, 1));
  _mm_storeu_ps(dst + 16, _mm256_extractf128_ps(b, 1));
  _mm_storeu_ps(dst + 20, _mm256_extractf128_ps(c, 1));
}

// Weights of influence k for the 8 vertices of a group.
template <int N>
ANIMA_AVX2 inline void loadGroupWeights8(const float* jw, __m256* out) {
  if constexpr (N == 4) {
    __m256 a = load2x4(jw, jw + 16), b = load2x4(jw + 4, jw + 20);
    __m256 c = load2x4(jw + 8, jw + 24), d = load2x4(jw + 12, jw + 28);
    transpose4x2(a, b, c, d);
    out[0] = a; out[1] = b; out[2] = c; out[3] = d;
  } else {
    const __m256i lanes = _mm256_setr_epi32(0, N, 2 * N, 3 * N, 4 * N, 5 * N, 6 * N, 7 * N);
    for (int k = 0; k < N; ++k) out[k] = _mm256_i32gather_ps(jw + k, lanes, 4);
  }
}

// Real (half = 0) or dual (half = 4) parts of influence k of a group, as x, y, z, w registers.
template <int N>
ANIMA_AVX2 inline void gatherDq8(const float* dqs, const std::uint16_t* ji, int k, int half,
                                 __m256& x, __m256& y, __m256& z, __m256& w) {
  auto at = [&](int lane) { return dqs + std::size_t{ji[lane * N + k]} * 8 + half; };
  x = load2x4(at(0), at(4));
  y = load2x4(at(1), at(5));
  z = load2x4(at(2), at(6));
  w = load2x4(at(3), at(7));
  transpose4x2(x, y, z, w);
}

struct DqsGroup8 {
  __m256 r[4], d[4], s;
};

template <int N>
ANIMA_AVX2 inline void dqsBlendGroup8(const float* dqs, const std::uint16_t* ji, const float* jw,
                                      DqsGroup8& out) {
  const __m256 sign_bit = _mm256_set1_ps(-0.0f);
  const __m256 zero = _mm256_setzero_ps();
  __m256 wks[N];
  loadGroupWeights8<N>(jw, wks);
  __m256 fx, fy, fz, fw;
  gatherDq8<N>(dqs, ji, 0, 0, fx, fy, fz, fw);
  __m256 rx = _mm256_mul_ps(fx, wks[0]), ry = _mm256_mul_ps(fy, wks[0]);
  __m256 rz = _mm256_mul_ps(fz, wks[0]), rw = _mm256_mul_ps(fw, wks[0]);
  for (int k = 1; k < N; ++k) {
    __m256 ax, ay, az, aw;
    gatherDq8<N>(dqs, ji, k, 0, ax, ay, az, aw);
    const __m256 dot = _mm256_fmadd_ps(ax, fx, _mm256_fmadd_ps(ay, fy, _mm256_fmadd_ps(az, fz, _mm256_mul_ps(aw, fw))));
    const __m256 wk = _mm256_xor_ps(wks[k], _mm256_and_ps(_mm256_cmp_ps(dot, zero, _CMP_LT_OQ), sign_bit));
    wks[k] = wk;
    rx = _mm256_fmadd_ps(ax, wk, rx); ry = _mm256_fmadd_ps(ay, wk, ry);
    rz = _mm256_fmadd_ps(az, wk, rz); rw = _mm256_fmadd_ps(aw, wk, rw);
  }
  __m256 dx = zero, dy = zero, dz = zero, dw = zero;
  for (int k = 0; k < N; ++k) {
    __m256 bx, by, bz, bw;
    gatherDq8<N>(dqs, ji, k, 4, bx, by, bz, bw);
    const __m256 wk = wks[k];
    dx = _mm256_fmadd_ps(bx, wk, dx); dy = _mm256_fmadd_ps(by, wk, dy);
    dz = _mm256_fmadd_ps(bz, wk, dz); dw = _mm256_fmadd_ps(bw, wk, dw);
  }
  const __m256 len2 = _mm256_max_ps(
      _mm256_fmadd_ps(rx, rx, _mm256_fmadd_ps(ry, ry, _mm256_fmadd_ps(rz, rz, _mm256_mul_ps(rw, rw)))),
      _mm256_set1_ps(1e-30f));
  out.s = _mm256_div_ps(_mm256_set1_ps(2.0f), len2);
  out.r[0] = rx; out.r[1] = ry; out.r[2] = rz; out.r[3] = rw;
  out.d[0] = dx; out.d[1] = dy; out.d[2] = dz; out.d[3] = dw;
}

// v' = v + s r x (r x v + rw v).
ANIMA_AVX2 inline void dqsRotate8(const DqsGroup8& q, __m256 vx, __m256 vy, __m256 vz, __m256& ox,
                                  __m256& oy, __m256& oz) {
  const __m256 rx = q.r[0], ry = q.r[1], rz = q.r[2], rw = q.r[3];
  const __m256 cx = _mm256_fmadd_ps(rw, vx, _mm256_fmsub_ps(ry, vz, _mm256_mul_ps(rz, vy)));
  const __m256 cy = _mm256_fmadd_ps(rw, vy, _mm256_fmsub_ps(rz, vx, _mm256_mul_ps(rx, vz)));
  const __m256 cz = _mm256_fmadd_ps(rw, vz, _mm256_fmsub_ps(rx, vy, _mm256_mul_ps(ry, vx)));
  ox = _mm256_fmadd_ps(q.s, _mm256_fmsub_ps(ry, cz, _mm256_mul_ps(rz, cy)), vx);
  oy = _mm256_fmadd_ps(q.s, _mm256_fmsub_ps(rz, cx, _mm256_mul_ps(rx, cz)), vy);
  oz = _mm256_fmadd_ps(q.s, _mm256_fmsub_ps(rx, cy, _mm256_mul_ps(ry, cx)), vz);
}

template <bool kNormals>
ANIMA_AVX2 inline void dqsTransformGroup8(const DqsGroup8& q, const float* pos, const float* nrm,
                                          float* opos, float* onrm) {
  const __m256 rx = q.r[0], ry = q.r[1], rz = q.r[2], rw = q.r[3];
  const __m256 dx = q.d[0], dy = q.d[1], dz = q.d[2], dw = q.d[3];
  // Translation: s (rw d - dw r + r x d).
  const __m256 tx = _mm256_mul_ps(q.s, _mm256_fmsub_ps(rw, dx, _mm256_fmsub_ps(dw, rx, _mm256_fmsub_ps(ry, dz, _mm256_mul_ps(rz, dy)))));
  const __m256 ty = _mm256_mul_ps(q.s, _mm256_fmsub_ps(rw, dy, _mm256_fmsub_ps(dw, ry, _mm256_fmsub_ps(rz, dx, _mm256_mul_ps(rx, dz)))));
  const __m256 tz = _mm256_mul_ps(q.s, _mm256_fmsub_ps(rw, dz, _mm256_fmsub_ps(dw, rz, _mm256_fmsub_ps(rx, dy, _mm256_mul_ps(ry, dx)))));
  __m256 px, py, pz, ox, oy, oz;
  loadSoa8(pos, px, py, pz);
  dqsRotate8(q, px, py, pz, ox, oy, oz);
  storeSoa8(opos, _mm256_add_ps(ox, tx), _mm256_add_ps(oy, ty), _mm256_add_ps(oz, tz));
  if constexpr (kNormals) {
    loadSoa8(nrm, px, py, pz);
    dqsRotate8(q, px, py, pz, ox, oy, oz);
    storeSoa8(onrm, ox, oy, oz);
  }
}

template <int N, bool kNormals>
ANIMA_AVX2 void dqsKernelAvx2(const float* dqs, const std::uint16_t* idx, const float* w,
                              const float* pos, const float* nrm, float* opos, float* onrm,
                              std::size_t groups) {
  constexpr std::size_t kBatch = 4;  // groups per batch: 32 vertices, as in the SSE2 kernel
  DqsGroup8 batch[kBatch];
  for (std::size_t g0 = 0; g0 < groups; g0 += kBatch) {
    const std::size_t count = groups - g0 < kBatch ? groups - g0 : kBatch;
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t g = g0 + i;
      dqsBlendGroup8<N>(dqs, idx + g * 8 * N, w + g * 8 * N, batch[i]);
    }
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t g = g0 + i;
      dqsTransformGroup8<kNormals>(batch[i], pos + g * 24, kNormals ? nrm + g * 24 : nullptr,
                                   opos + g * 24, kNormals ? onrm + g * 24 : nullptr);
    }
  }
}

#endif  // ANIMA_HAVE_AVX2

#if defined(__SSE2__)

template <int N>
void lbsDispatchNormals(const SkinningJob& j, SimdLevel level) {
  const float* mats = &j.joint_matrices[0][0][0];
  const float* pos = &j.positions[0].x;
  const float* nrm = j.normals.empty() ? nullptr : &j.normals[0].x;
  float* opos = &j.out_positions[0].x;
  float* onrm = j.normals.empty() ? nullptr : &j.out_normals[0].x;
  const std::uint16_t* idx = j.joint_indices.data();
  const float* w = j.joint_weights.data();
  const std::size_t n = j.positions.size();
#if defined(ANIMA_HAVE_AVX2)
  if (level == SimdLevel::kAvx2) {
    if ((reinterpret_cast<std::uintptr_t>(mats) & 31) == 16) {
      lbsAvx2<N, true>(mats, idx, w, pos, nrm, opos, onrm, n);
    } else {
      lbsAvx2<N, false>(mats, idx, w, pos, nrm, opos, onrm, n);
    }
    return;
  }
#endif
  (void)level;
  if (nrm == nullptr) {
    lbsKernel<N, false>(mats, idx, w, pos, nullptr, opos, nullptr, n);
  } else {
    lbsKernel<N, true>(mats, idx, w, pos, nrm, opos, onrm, n);
  }
}

// Runs the SIMD kernel over whole groups; returns the number of vertices done (the rest, fewer
// than 4, go through dqsVertex).
template <int N>
std::size_t dqsDispatchNormals(const DqSkinningJob& j, SimdLevel level) {
  const float* dqs = &j.joint_dual_quats[0].real.x;
  const float* pos = &j.positions[0].x;
  const float* nrm = j.normals.empty() ? nullptr : &j.normals[0].x;
  float* opos = &j.out_positions[0].x;
  float* onrm = j.normals.empty() ? nullptr : &j.out_normals[0].x;
  const std::uint16_t* idx = j.joint_indices.data();
  const float* w = j.joint_weights.data();
  std::size_t done = 0;
#if defined(ANIMA_HAVE_AVX2)
  if (level == SimdLevel::kAvx2) {
    const std::size_t groups8 = j.positions.size() / 8;
    if (nrm == nullptr) {
      dqsKernelAvx2<N, false>(dqs, idx, w, pos, nullptr, opos, nullptr, groups8);
    } else {
      dqsKernelAvx2<N, true>(dqs, idx, w, pos, nrm, opos, onrm, groups8);
    }
    done = groups8 * 8;  // a remaining group of 4 goes through the SSE2 kernel below
  }
#endif
  (void)level;
  const std::size_t groups = (j.positions.size() - done) / 4;
  const std::size_t f = done * 3;
  if (nrm == nullptr) {
    dqsKernel<N, false>(dqs, idx + done * N, w + done * N, pos + f, nullptr, opos + f, nullptr, groups);
  } else {
    dqsKernel<N, true>(dqs, idx + done * N, w + done * N, pos + f, nrm + f, opos + f, onrm + f, groups);
  }
  return done + groups * 4;
}

#endif  // __SSE2__

}  // namespace

bool SkinningJob::validate() const { return validateSkinning(*this, joint_matrices.size()); }

bool SkinningJob::run() const {
  if (!validate()) return false;
  if (positions.empty()) return true;
#if defined(__SSE2__)
  const SimdLevel level = simdLevel();
  switch (influences) {
    case 1: lbsDispatchNormals<1>(*this, level); break;
    case 2: lbsDispatchNormals<2>(*this, level); break;
    case 3: lbsDispatchNormals<3>(*this, level); break;
    case 4: lbsDispatchNormals<4>(*this, level); break;
    case 5: lbsDispatchNormals<5>(*this, level); break;
    case 6: lbsDispatchNormals<6>(*this, level); break;
    case 7: lbsDispatchNormals<7>(*this, level); break;
    default: lbsDispatchNormals<8>(*this, level); break;
  }
#else
  const std::size_t k = static_cast<std::size_t>(influences);
  for (std::size_t v = 0; v < positions.size(); ++v) {
    glm::mat4 m(0.0f);
    for (std::size_t i = 0; i < k; ++i) {
      m += joint_matrices[joint_indices[v * k + i]] * joint_weights[v * k + i];
    }
    out_positions[v] = glm::vec3(m * glm::vec4(positions[v], 1.0f));
    if (!normals.empty()) out_normals[v] = glm::mat3(m) * normals[v];
  }
#endif
  return true;
}

bool DqSkinningJob::validate() const { return validateSkinning(*this, joint_dual_quats.size()); }

bool DqSkinningJob::run() const {
  if (!validate()) return false;
  if (positions.empty()) return true;
  std::size_t done = 0;
#if defined(__SSE2__)
  const SimdLevel level = simdLevel();
  switch (influences) {
    case 1: done = dqsDispatchNormals<1>(*this, level); break;
    case 2: done = dqsDispatchNormals<2>(*this, level); break;
    case 3: done = dqsDispatchNormals<3>(*this, level); break;
    case 4: done = dqsDispatchNormals<4>(*this, level); break;
    case 5: done = dqsDispatchNormals<5>(*this, level); break;
    case 6: done = dqsDispatchNormals<6>(*this, level); break;
    case 7: done = dqsDispatchNormals<7>(*this, level); break;
    default: done = dqsDispatchNormals<8>(*this, level); break;
  }
#endif
  const int k = influences;
  const std::size_t ku = static_cast<std::size_t>(k);
  for (std::size_t v = done; v < positions.size(); ++v) {
    dqsVertex(joint_dual_quats.data(), &joint_indices[v * ku], &joint_weights[v * ku], k,
              positions[v], normals.empty() ? nullptr : &normals[v], out_positions[v],
              normals.empty() ? nullptr : &out_normals[v]);
  }
  return true;
}

}  // namespace anima::body
