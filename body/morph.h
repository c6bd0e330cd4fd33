// Morph targets (blend shapes): base mesh + sum of weight * delta, positions and normals.
#pragma once

#include <cstdint>
#include <span>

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
// targets are fused into one blocked pass over the output (the block stays in L1); sparse ones
// are scattered afterwards. Normals are not renormalised. out may not alias base.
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

}  // namespace anima::body
