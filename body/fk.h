// Forward kinematics: local joint transforms to model space in one pass.
#pragma once

#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "body/transform.h"

namespace anima::body {

// out_model[i] = out_model[parents[i]] * toMatrix(local[i]), roots use `root`.
// Requires depth-first order (parents[i] < i). Caller owns every buffer; no allocation.
struct LocalToModelJob {
  std::span<const std::int16_t> parents;  // Skeleton::parents
  std::span<const Transform> local;       // one per joint, parent space
  glm::mat4 root{1.0f};                   // model space of the roots' parent (affine)
  std::span<glm::mat4> out_model;         // one per joint, model space (affine, last row 0 0 0 1)

  // False if sizes differ or a parent index is not before its child.
  bool validate() const;
  // Runs validate() first; false (and out_model untouched) if it fails.
  bool run() const;
};

// Model-space transforms as TRS (exact for uniform scale), for IK code that prefers quaternions.
// Same contract as LocalToModelJob.
bool localToModel(std::span<const std::int16_t> parents, std::span<const Transform> local,
                  const Transform& root, std::span<Transform> out_model);

}  // namespace anima::body
