#include <doctest/doctest.h>

#include <cmath>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "body/detail/testing.h"
#include "body/dual_quat.h"
#include "body/morph.h"
#include "body/skinning.h"
#include "body/transform.h"
#include "test_util.h"

using namespace anima::body;
using anima::body::test::deg;

namespace {

// A cylinder of radius 0.1 m along +X from 0 to 2, its joint at x = 1: bone 0 holds x < 1, bone 1
// x > 1, with weights blending linearly over [0.5, 1.5].
struct Cylinder {
  std::vector<glm::vec3> positions, normals;
  std::vector<std::uint16_t> joints;
  std::vector<float> weights;
  static constexpr float kRadius = 0.1f;
  Cylinder(int rings = 41, int segments = 16) {
    for (int r = 0; r < rings; ++r) {
      const float x = 2.0f * static_cast<float>(r) / static_cast<float>(rings - 1);
      const float w1 = glm::clamp(x - 0.5f, 0.0f, 1.0f);
      for (int s = 0; s < segments; ++s) {
        const float a = 2.0f * 3.14159265f * static_cast<float>(s) / static_cast<float>(segments);
        const glm::vec3 n(0.0f, std::cos(a), std::sin(a));
        positions.push_back(glm::vec3(x, 0, 0) + n * kRadius);
        normals.push_back(n);
        joints.insert(joints.end(), {0, 1, 0, 0});
        weights.insert(weights.end(), {1.0f - w1, w1, 0.0f, 0.0f});
      }
    }
  }
};

// Mean distance from the X axis of the vertices at x = 1 (the middle ring).
float middleRadius(const std::vector<glm::vec3>& skinned, int rings = 41, int segments = 16) {
  float sum = 0.0f;
  const int ring = rings / 2;
  for (int s = 0; s < segments; ++s) {
    const glm::vec3 p = skinned[static_cast<std::size_t>(ring * segments + s)];
    sum += std::sqrt(p.y * p.y + p.z * p.z);
  }
  return sum / static_cast<float>(segments);
}

}  // namespace

TEST_SUITE("body") {

TEST_CASE("dqsKeepsTheVolumeOfATwistedJointWhereLbsCollapsesIt") {
  Cylinder c;
  // Bone 1 twisted 180 degrees about the cylinder's own axis (X), pivot on the axis.
  const glm::quat twist = glm::angleAxis(deg(180), glm::vec3(1, 0, 0));
  const glm::mat4 mats[2] = {glm::mat4(1.0f), glm::mat4_cast(twist)};
  const DualQuat dqs[2] = {DualQuat{}, DualQuat::fromRigid(twist, glm::vec3(0))};
  std::vector<glm::vec3> lbs(c.positions.size()), lbs_n(c.positions.size());
  std::vector<glm::vec3> dq(c.positions.size()), dq_n(c.positions.size());
  REQUIRE(SkinningJob{4, mats, c.joints, c.weights, c.positions, c.normals, lbs, lbs_n}.run());
  REQUIRE(DqSkinningJob{4, dqs, c.joints, c.weights, c.positions, c.normals, dq, dq_n}.run());
  const float r_lbs = middleRadius(lbs), r_dqs = middleRadius(dq);
  MESSAGE("middle radius: rest ", Cylinder::kRadius, ", LBS ", r_lbs, ", DQS ", r_dqs);
  CHECK(r_lbs < 0.01f * Cylinder::kRadius);                       // candy-wrapper collapse
  CHECK(r_dqs == doctest::Approx(Cylinder::kRadius).epsilon(1e-3));  // radius kept
  // DQS keeps every ring's radius and normals unit length.
  for (std::size_t v = 0; v < dq.size(); ++v) {
    CHECK(std::sqrt(dq[v].y * dq[v].y + dq[v].z * dq[v].z) == doctest::Approx(Cylinder::kRadius).epsilon(1e-3));
    CHECK(glm::length(dq_n[v]) == doctest::Approx(1.0f).epsilon(1e-4));
  }
}

// Runs `body` once per SIMD level this build and CPU offer (SSE2 and, where the CPU has it,
// AVX2), restoring the level that was active.
template <class F>
void forEachSimdLevel(F&& body) {
  const SimdLevel saved = simdLevel();
  for (SimdLevel level : availableSimdLevels()) {
    REQUIRE(detail::setSimdLevel(level));
    CAPTURE(simdLevelName(level));
    body(level);
  }
  REQUIRE(detail::setSimdLevel(saved));
}

TEST_CASE("simdLevelsAreListedAndOnlyListedLevelsCanBeForced") {
  const auto levels = availableSimdLevels();
  REQUIRE(!levels.empty());
  MESSAGE("body SIMD levels: ", levels.size(), ", active ", std::string(simdLevelName(simdLevel())));
  bool active_listed = false;
  for (SimdLevel l : levels) active_listed = active_listed || l == simdLevel();
  CHECK(active_listed);
#if defined(__SSE2__)
  CHECK(levels.front() == SimdLevel::kSse2);
  CHECK_FALSE(detail::setSimdLevel(SimdLevel::kScalar));  // not a kernel of SSE2 builds
#endif
}

TEST_CASE("skinningKernelsMatchAScalarReferenceForEveryInfluenceCountAndSimdLevel") {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const int joints = 12;
  std::vector<glm::mat4> mats(joints);
  std::vector<DualQuat> dqs(joints);
  for (int j = 0; j < joints; ++j) {
    const glm::quat q = glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng)));
    const glm::vec3 t(u(rng), u(rng), u(rng));
    dqs[j] = DualQuat::fromRigid(q, t);
    mats[j] = toMatrix(dqs[j]);
  }
  // The matrices at a 32-byte boundary and at 16 mod 32 (the AVX2 LBS kernel pairs columns
  // differently for each).
  alignas(64) static unsigned char storage[(joints + 1) * sizeof(glm::mat4)];
  for (std::size_t offset : {std::size_t{0}, std::size_t{16}}) {
    glm::mat4* placed = reinterpret_cast<glm::mat4*>(storage + offset);
    for (int j = 0; j < joints; ++j) new (placed + j) glm::mat4(mats[j]);
    const std::span<const glm::mat4> mat_span(placed, joints);
    for (int k = 1; k <= kMaxSkinInfluences; ++k) {
      // Vertex counts below, between and above the 4- and 8-vertex groups: every tail path.
      for (std::size_t n : {1, 3, 5, 7, 13, 37, 61}) {
        CAPTURE(offset);
        CAPTURE(k);
        CAPTURE(n);
        std::vector<glm::vec3> pos(n), nrm(n);
        std::vector<std::uint16_t> idx(n * k);
        std::vector<float> w(n * k);
        for (std::size_t v = 0; v < n; ++v) {
          pos[v] = {u(rng), u(rng), u(rng)};
          nrm[v] = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
          float sum = 0.0f;
          for (int i = 0; i < k; ++i) {
            idx[v * k + i] = static_cast<std::uint16_t>(rng() % joints);
            w[v * k + i] = 0.1f + std::fabs(u(rng));
            sum += w[v * k + i];
          }
          for (int i = 0; i < k; ++i) w[v * k + i] /= sum;
        }
        REQUIRE(validateInfluences(idx, joints));
        forEachSimdLevel([&](SimdLevel) {
          std::vector<glm::vec3> op(n), on(n), dp(n), dn(n), op_only(n), dp_only(n);
          REQUIRE(SkinningJob{k, mat_span, idx, w, pos, nrm, op, on}.run());
          REQUIRE(DqSkinningJob{k, dqs, idx, w, pos, nrm, dp, dn}.run());
          REQUIRE(SkinningJob{k, mat_span, idx, w, pos, {}, op_only, {}}.run());  // no normals
          REQUIRE(DqSkinningJob{k, dqs, idx, w, pos, {}, dp_only, {}}.run());
          for (std::size_t v = 0; v < n; ++v) {
            glm::mat4 m(0.0f);
            DualQuat b = dqs[idx[v * k]] * w[v * k];
            for (int i = 0; i < k; ++i) m += mats[idx[v * k + i]] * w[v * k + i];
            for (int i = 1; i < k; ++i) {
              const DualQuat& q = dqs[idx[v * k + i]];
              const float s = glm::dot(q.real, dqs[idx[v * k]].real) < 0 ? -1.0f : 1.0f;
              b = b + q * (s * w[v * k + i]);
            }
            b = normalize(b);
            const glm::vec3 ref_p = glm::vec3(m * glm::vec4(pos[v], 1));
            CHECK(glm::length(op[v] - ref_p) < 1e-4f);
            CHECK(glm::length(op_only[v] - ref_p) < 1e-4f);
            CHECK(glm::length(on[v] - glm::mat3(m) * nrm[v]) < 1e-4f);
            CHECK(glm::length(dp[v] - transformPoint(b, pos[v])) < 1e-4f);
            CHECK(glm::length(dp_only[v] - transformPoint(b, pos[v])) < 1e-4f);
            CHECK(glm::length(dn[v] - transformVector(b, nrm[v])) < 1e-4f);
          }
        });
      }
    }
  }
}

TEST_CASE("skinningValidateRejectsBadSizesAndCounts") {
  const glm::mat4 mats[1] = {glm::mat4(1.0f)};
  std::vector<glm::vec3> pos(2), out(2), none;
  std::vector<std::uint16_t> idx(8, 0);
  std::vector<float> w(8, 0.25f);
  CHECK(SkinningJob{4, mats, idx, w, pos, none, out, none}.validate());
  CHECK_FALSE(SkinningJob{9, mats, idx, w, pos, none, out, none}.validate());
  CHECK_FALSE(SkinningJob{3, mats, idx, w, pos, none, out, none}.validate());
  CHECK_FALSE(SkinningJob{4, {}, idx, w, pos, none, out, none}.validate());
  CHECK_FALSE(SkinningJob{4, mats, idx, w, pos, pos, out, none}.validate());
  idx[3] = 1;
  CHECK_FALSE(validateInfluences(idx, 1));
}

TEST_CASE("morphAddsWeightedDenseAndSparseDeltas") {
  const std::size_t n = 600;  // spans several blocks
  std::vector<glm::vec3> base(n), base_n(n, glm::vec3(0, 0, 1));
  for (std::size_t v = 0; v < n; ++v) base[v] = {float(v), 0, 0};
  std::vector<glm::vec3> d0(n, glm::vec3(0, 1, 0)), d0n(n, glm::vec3(0.1f, 0, 0));
  std::vector<glm::vec3> d1(n, glm::vec3(0, 0, 2));
  const std::vector<std::uint32_t> sparse_idx = {3, 599};
  const std::vector<glm::vec3> sparse_d = {{1, 0, 0}, {0, 0, -1}};
  const MorphTargetView targets[] = {{{}, d0, d0n}, {{}, d1, {}}, {sparse_idx, sparse_d, {}}};
  const float weights[] = {0.5f, 0.0f, 2.0f};
  std::vector<glm::vec3> out(n), out_n(n);
  MorphJob job{base, base_n, targets, weights, out, out_n};
  REQUIRE(job.run());
  CHECK(glm::length(out[10] - glm::vec3(10, 0.5f, 0)) < 1e-6f);
  CHECK(glm::length(out[3] - glm::vec3(5, 0.5f, 0)) < 1e-6f);
  CHECK(glm::length(out[599] - glm::vec3(599, 0.5f, -2)) < 1e-4f);
  CHECK(glm::length(out_n[200] - glm::vec3(0.05f, 0, 1)) < 1e-6f);
  const std::vector<std::uint32_t> bad_idx = {3, 600};
  const MorphTargetView bad[] = {{bad_idx, sparse_d, {}}};
  const float one[] = {1.0f};
  CHECK_FALSE(MorphJob{base, base_n, bad, one, out, out_n}.validate());
}

TEST_CASE("morphMatchesAScalarReferenceAtEverySimdLevel") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  // Vertex counts around the SSE2 chunk (16 floats) and the AVX2 block (2,048 floats = 682.7
  // vertices); target counts around the groups of 4 and past one fused pass (64).
  for (std::size_t n : {1, 5, 683, 1367}) {
    for (std::size_t targets : {0, 1, 3, 5, 17, 70}) {
      CAPTURE(n);
      CAPTURE(targets);
      std::vector<glm::vec3> base(n), base_n(n);
      for (auto& p : base) p = {u(rng), u(rng), u(rng)};
      for (auto& p : base_n) p = {u(rng), u(rng), u(rng)};
      std::vector<std::vector<glm::vec3>> dp(targets), dn(targets);
      std::vector<std::vector<std::uint32_t>> sparse(targets);
      std::vector<MorphTargetView> views;
      std::vector<float> weights;
      for (std::size_t t = 0; t < targets; ++t) {
        const bool is_sparse = t % 5 == 4;
        const std::size_t m = is_sparse ? (n + 2) / 3 : n;
        for (std::size_t i = 0; i < m; ++i) {
          if (is_sparse) sparse[t].push_back(static_cast<std::uint32_t>((i * 3) % n));
          dp[t].push_back(glm::vec3(u(rng), u(rng), u(rng)) * 0.1f);
          dn[t].push_back(glm::vec3(u(rng), u(rng), u(rng)) * 0.1f);
        }
        views.push_back({sparse[t], dp[t], t % 3 == 2 ? std::span<const glm::vec3>() : dn[t]});
        weights.push_back(t % 7 == 6 ? 0.0f : u(rng));  // some inactive targets
      }
      std::vector<glm::vec3> ref = base, ref_n = base_n;
      for (std::size_t t = 0; t < targets; ++t) {
        if (weights[t] == 0.0f) continue;
        for (std::size_t i = 0; i < dp[t].size(); ++i) {
          const std::size_t v = sparse[t].empty() ? i : sparse[t][i];
          ref[v] += dp[t][i] * weights[t];
          if (!views[t].normal_deltas.empty()) ref_n[v] += dn[t][i] * weights[t];
        }
      }
      forEachSimdLevel([&](SimdLevel) {
        std::vector<glm::vec3> out(n), out_n(n), out_only(n);
        REQUIRE(MorphJob{base, base_n, views, weights, out, out_n}.run());
        REQUIRE(MorphJob{base, {}, views, weights, out_only, {}}.run());
        for (std::size_t v = 0; v < n; ++v) {
          CHECK(glm::length(out[v] - ref[v]) < 1e-5f);
          CHECK(glm::length(out_only[v] - ref[v]) < 1e-5f);
          CHECK(glm::length(out_n[v] - ref_n[v]) < 1e-5f);
        }
      });
    }
  }
}

TEST_CASE("quantisedMorphTargetsStayWithinATenthOfAMillimetreOfFloat") {
  // 16 dense targets, deltas up to 0.2 m (positions) and 1 (normals), weights in [0, 1]: the
  // bound documented in morph.h.
  const std::size_t n = 1001;  // not a multiple of the SIMD chunk: exercises the tail
  std::mt19937 rng(16);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<glm::vec3> base(n), base_n(n);
  for (auto& p : base) p = {u(rng), u(rng), u(rng)};
  for (auto& p : base_n) p = glm::normalize(glm::vec3(u(rng), u(rng), 2.0f));
  std::vector<std::vector<glm::vec3>> dp(16), dn(16);
  std::vector<MorphTargetView> views;
  std::vector<float> weights;
  for (int t = 0; t < 16; ++t) {
    const float range = t == 3 ? 0.0f : 0.2f / static_cast<float>(1 + t % 4);  // one all-zero target
    for (std::size_t v = 0; v < n; ++v) {
      dp[t].push_back(glm::vec3(u(rng), u(rng), u(rng)) * range);
      dn[t].push_back(glm::vec3(u(rng), u(rng), u(rng)));
    }
    views.push_back({{}, dp[t], dn[t]});
    weights.push_back(t == 5 ? 0.0f : std::fabs(u(rng)));
  }
  weights[0] = 1.0f;
  QuantizedMorphTargets q;
  REQUIRE(quantizeMorphTargets(views, n, q));
  CHECK(q.positions.size() == 8 * n * 3 * 2);  // half the bytes of the float deltas
  std::vector<glm::vec3> ref(n), ref_n(n), out(n), out_n(n);
  REQUIRE(MorphJob{base, base_n, views, weights, ref, ref_n}.run());
  forEachSimdLevel([&](SimdLevel) {  // the int16 kernel has SSE2 and AVX2 forms
    std::fill(out.begin(), out.end(), glm::vec3(0.0f));
    REQUIRE(QuantizedMorphJob{&q, base, base_n, weights, out, out_n}.run());
    float worst = 0.0f, worst_n = 0.0f;
    for (std::size_t v = 0; v < n; ++v) {
      for (int c = 0; c < 3; ++c) {
        worst = std::max(worst, std::fabs(out[v][c] - ref[v][c]));
        worst_n = std::max(worst_n, std::fabs(out_n[v][c] - ref_n[v][c]));
      }
    }
    MESSAGE("quantised morph error: positions ", worst, " m, normals ", worst_n);
    CHECK(worst < 1e-4f);
    CHECK(worst_n < 1e-3f);
  });
  // An odd target count pairs the last target with nothing.
  std::vector<float> w15(weights.begin(), weights.begin() + 15);
  REQUIRE(quantizeMorphTargets(std::span(views).first(15), n, q));
  REQUIRE(MorphJob{base, base_n, std::span(views).first(15), w15, ref, ref_n}.run());
  REQUIRE(QuantizedMorphJob{&q, base, base_n, w15, out, out_n}.run());
  for (std::size_t v = 0; v < n; ++v) CHECK(glm::length(out[v] - ref[v]) < 1e-4f);
}

TEST_CASE("quantisedMorphRejectsSparseTargetsAndBadSizes") {
  const std::vector<glm::vec3> base(4), d(4, glm::vec3(0.01f)), two(2, glm::vec3(0.01f));
  const std::vector<std::uint32_t> idx = {0, 1};
  QuantizedMorphTargets q;
  const MorphTargetView sparse[] = {{idx, two, {}}};
  CHECK_FALSE(quantizeMorphTargets(sparse, 4, q));
  const MorphTargetView short_target[] = {{{}, two, {}}};
  CHECK_FALSE(quantizeMorphTargets(short_target, 4, q));
  const MorphTargetView mixed[] = {{{}, d, d}, {{}, d, {}}};  // normals on one target only
  CHECK_FALSE(quantizeMorphTargets(mixed, 4, q));
  const MorphTargetView ok[] = {{{}, d, {}}};
  REQUIRE(quantizeMorphTargets(ok, 4, q));
  std::vector<glm::vec3> out(4);
  const float one[] = {1.0f}, two_w[] = {1.0f, 1.0f};
  CHECK(QuantizedMorphJob{&q, base, {}, one, out, {}}.validate());
  CHECK_FALSE(QuantizedMorphJob{&q, base, {}, two_w, out, {}}.validate());
  CHECK_FALSE(QuantizedMorphJob{nullptr, base, {}, one, out, {}}.validate());
  REQUIRE(QuantizedMorphJob{&q, base, {}, one, out, {}}.run());
  CHECK(glm::length(out[2] - glm::vec3(0.01f)) < 1e-6f);
}

}  // TEST_SUITE
