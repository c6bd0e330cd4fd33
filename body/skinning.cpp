// CPU skinning kernels.
// LBS: Magnenat-Thalmann et al. 1988 "joint-dependent local deformations" / the standard
// "smooth skinning"; per vertex the influence matrices are blended column by column in SIMD
// registers (as in ozz-animation's SkinningJob), then applied to position and normal.
// DQS: Kavan, Collins, Zara, O'Sullivan 2008, "Geometric skinning with approximate dual
// quaternion blending" (ACM TOG 27(4) 105): blend dual quaternions with the sign of the first
// influence, normalise, apply. Four vertices per SIMD register (structure of arrays), with the
// joints' dual quaternions gathered and transposed.
#include "body/skinning.h"

#include <cmath>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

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

template <int N>
void lbsDispatchNormals(const SkinningJob& j) {
  const float* mats = &j.joint_matrices[0][0][0];
  const float* pos = &j.positions[0].x;
  float* opos = &j.out_positions[0].x;
  if (j.normals.empty()) {
    lbsKernel<N, false>(mats, j.joint_indices.data(), j.joint_weights.data(), pos, nullptr, opos,
                        nullptr, j.positions.size());
  } else {
    lbsKernel<N, true>(mats, j.joint_indices.data(), j.joint_weights.data(), pos,
                       &j.normals[0].x, opos, &j.out_normals[0].x, j.positions.size());
  }
}

template <int N>
void dqsDispatchNormals(const DqSkinningJob& j) {
  const std::size_t groups = j.positions.size() / 4;
  const float* dqs = &j.joint_dual_quats[0].real.x;
  const float* pos = &j.positions[0].x;
  float* opos = &j.out_positions[0].x;
  if (j.normals.empty()) {
    dqsKernel<N, false>(dqs, j.joint_indices.data(), j.joint_weights.data(), pos, nullptr, opos,
                        nullptr, groups);
  } else {
    dqsKernel<N, true>(dqs, j.joint_indices.data(), j.joint_weights.data(), pos, &j.normals[0].x,
                       opos, &j.out_normals[0].x, groups);
  }
}

#endif  // __SSE2__

}  // namespace

bool SkinningJob::validate() const { return validateSkinning(*this, joint_matrices.size()); }

bool SkinningJob::run() const {
  if (!validate()) return false;
  if (positions.empty()) return true;
#if defined(__SSE2__)
  switch (influences) {
    case 1: lbsDispatchNormals<1>(*this); break;
    case 2: lbsDispatchNormals<2>(*this); break;
    case 3: lbsDispatchNormals<3>(*this); break;
    case 4: lbsDispatchNormals<4>(*this); break;
    case 5: lbsDispatchNormals<5>(*this); break;
    case 6: lbsDispatchNormals<6>(*this); break;
    case 7: lbsDispatchNormals<7>(*this); break;
    default: lbsDispatchNormals<8>(*this); break;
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
  switch (influences) {
    case 1: dqsDispatchNormals<1>(*this); break;
    case 2: dqsDispatchNormals<2>(*this); break;
    case 3: dqsDispatchNormals<3>(*this); break;
    case 4: dqsDispatchNormals<4>(*this); break;
    case 5: dqsDispatchNormals<5>(*this); break;
    case 6: dqsDispatchNormals<6>(*this); break;
    case 7: dqsDispatchNormals<7>(*this); break;
    default: dqsDispatchNormals<8>(*this); break;
  }
  done = positions.size() / 4 * 4;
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
