// CPU skinning: linear blend (LBS) and dual quaternion (DQS), positions and normals.
//
// Data-oriented layout: vertex attributes as packed AoS glm::vec3 arrays, influences as two flat
// arrays of `influences` entries per vertex (joint index, weight). 1 to 8 influences per vertex;
// every count has a SIMD kernel and 4 has an unrolled fast path. Weights of a vertex should sum to
// 1 (they are not renormalised). Normals are transformed by the blended transform and not
// renormalised (LBS shortens them where joints disagree; renormalise in the shader if needed).
#pragma once

#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "body/dual_quat.h"

namespace anima::body {

inline constexpr int kMaxSkinInfluences = 8;

// Instruction set of the body kernels (skinning here, morphs in morph.h), chosen once, at the first
// job run or query: kAvx2 (8 lanes, FMA) when the CPU reports both AVX2 and FMA, else kSse2 (the
// x86-64 baseline, 4 lanes); kScalar only in builds without SSE2. The AVX2 kernels are compiled
// with a target attribute, so the default build (no -march) carries both and needs no flags.
// Override: environment variable ANIMA_SIMD=sse2 forces the SSE2 kernels (to measure both levels
// in one binary); ANIMA_SIMD=avx2 or an unknown value keeps the detected level. Results of the
// levels differ by rounding only (FMA contracts multiply-adds).
enum class SimdLevel : std::uint8_t { kScalar, kSse2, kAvx2 };

SimdLevel simdLevel();                  // the level the jobs use now
const char* simdLevelName(SimdLevel);   // "scalar", "sse2", "avx2"
// Levels this build and this CPU can run, slowest first (the last is the detected default).
// Tests switch between them with detail::setSimdLevel (body/detail/testing.h).
std::span<const SimdLevel> availableSimdLevels();

// True when every joint index is below joint_count and there are influences * vertex_count of
// them. The skinning jobs do not check indices per vertex (hot path): check once at load.
bool validateInfluences(std::span<const std::uint16_t> joint_indices, int joint_count);

// Skinning matrices: out[i] = model[joints[i]] * inverse_bind[i] (joints index the skeleton).
bool skinningMatrices(std::span<const glm::mat4> model, std::span<const int> joints,
                      std::span<const glm::mat4> inverse_bind, std::span<glm::mat4> out);

struct SkinningJob {
  int influences = 4;                           // per vertex, 1..8
  std::span<const glm::mat4> joint_matrices;    // skinning matrices (affine), model space
  std::span<const std::uint16_t> joint_indices;  // vertex_count * influences, into joint_matrices
  std::span<const float> joint_weights;          // vertex_count * influences
  std::span<const glm::vec3> positions;          // bind pose, mesh space
  std::span<const glm::vec3> normals;            // empty, or one per vertex
  std::span<glm::vec3> out_positions;            // one per vertex, model space
  std::span<glm::vec3> out_normals;              // same size as normals

  bool validate() const;  // sizes and influence count (not index ranges: validateInfluences)
  bool run() const;       // linear blend skinning
};

// Dual quaternion skinning (Kavan et al. 2008): same inputs with unit dual quaternions per joint
// (DualQuat::fromMatrix of each skinning matrix; scale is not supported by DQS). The blend is
// applied as the rigid transform of blend / |blend.real| (signs relative to the first influence),
// without normalising it first: one division per four vertices.
struct DqSkinningJob {
  int influences = 4;
  std::span<const DualQuat> joint_dual_quats;
  std::span<const std::uint16_t> joint_indices;
  std::span<const float> joint_weights;
  std::span<const glm::vec3> positions;
  std::span<const glm::vec3> normals;
  std::span<glm::vec3> out_positions;
  std::span<glm::vec3> out_normals;

  bool validate() const;
  bool run() const;
};

}  // namespace anima::body
