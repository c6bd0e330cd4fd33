// Morph targets (blend shapes): base mesh + sum of weight * delta, positions and normals.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace anima::body {

// One target. Dense: `vertices` empty and one delta per base vertex. Sparse: the deltas belong to
// the listed base vertices (each index below the base vertex count, checked by validate()).
struct MorphTargetView {
  std::span<const std::uint32_t> vertices;
  std::span<const glm::vec3> position_deltas;  // metres, mesh space
  std::span<const glm::vec3> normal_deltas;    // empty, or as many as position_deltas
};

// out = base + sum_t weights[t] * delta_t, with targets whose |weight| < 1e-6 skipped. Dense
// targets are fused into one pass over the output (up to 64 per pass, summed in registers per
// chunk of 16 floats); sparse ones are scattered afterwards. Normals are not renormalised. out may
// not alias base. QuantizedMorphJob below is the faster runtime form of dense targets.
struct MorphJob {
  std::span<const glm::vec3> base_positions;
  std::span<const glm::vec3> base_normals;     // empty, or one per vertex
  std::span<const MorphTargetView> targets;
  std::span<const float> weights;              // one per target, usually in [0, 1]
  std::span<glm::vec3> out_positions;          // one per vertex
  std::span<glm::vec3> out_normals;            // same size as base_normals

  bool validate() const;
  bool run() const;
};

// Dense targets with deltas quantised to int16 (half the bytes of float: 16 targets of 3,000
// P+N vertices are 576 KB and stay in L2), built once at load time. Each target's deltas are
// stored as round(delta / step) with step = max |component| / 32767 per attribute; targets are
// stored in interleaved pairs so that the job sums two targets per multiply-add (pmaddwd).
// Error per output component, in metres for positions: at most (active targets) x max over the
// targets of |weight| x step (delta rounding plus the int16 weights of each pair); with weights in
// [0, 1], 16 targets and deltas up to 0.2 m that is under 1e-4 m (tests/body/skinning_tests.cpp).
struct QuantizedMorphTargets {
  std::size_t vertex_count = 0;
  std::size_t target_count = 0;
  bool has_normals = false;                 // every target has normal deltas
  std::vector<std::int16_t> positions;      // pair p, float index i: [(p * 3n + i) * 2 + (t & 1)]
  std::vector<std::int16_t> normals;        // same layout, empty without normals
  std::vector<float> position_step;         // per target, metres per unit
  std::vector<float> normal_step;           // per target
};

// Quantises dense targets (vertices empty, vertex_count deltas each). False if a target is sparse,
// sizes disagree, a delta is not finite, or only some targets have normal deltas.
bool quantizeMorphTargets(std::span<const MorphTargetView> targets, std::size_t vertex_count,
                          QuantizedMorphTargets& out);

// out = base + sum_t weights[t] * delta_t over quantised targets (|weight| < 1e-6 skipped, both
// of a pair skipped together). One pass over the output; no allocation. out may not alias base.
struct QuantizedMorphJob {
  const QuantizedMorphTargets* targets = nullptr;
  std::span<const glm::vec3> base_positions;  // targets->vertex_count
  std::span<const glm::vec3> base_normals;    // empty, or one per vertex
  std::span<const float> weights;             // targets->target_count
  std::span<glm::vec3> out_positions;
  std::span<glm::vec3> out_normals;           // same size as base_normals

  bool validate() const;
  bool run() const;
};

}  // namespace anima::body
