// Local-to-model in one forward pass over depth-first joints (ozz-animation LocalToModelJob).
// Affine-only products: 3x3 * 3x3 plus a translation, 36 multiply-adds per joint instead of 64.
#include "body/fk.h"

namespace anima::body {

namespace {

bool validParents(std::span<const std::int16_t> parents) {
  for (std::size_t i = 0; i < parents.size(); ++i) {
    if (parents[i] < -1 || parents[i] >= static_cast<int>(i)) return false;
  }
  return true;
}

}  // namespace

bool LocalToModelJob::validate() const {
  return local.size() == parents.size() && out_model.size() == parents.size() &&
         validParents(parents);
}

bool LocalToModelJob::run() const {
  if (!validate()) return false;
  const std::size_t n = parents.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Transform& t = local[i];
    const glm::quat& q = t.rotation;
    // Rotation matrix columns scaled by scale (glm::mat3_cast inlined, affine).
    const float xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
    const float xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
    const float wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
    const glm::vec3 c0 = glm::vec3(1.0f - 2.0f * (yy + zz), 2.0f * (xy + wz), 2.0f * (xz - wy)) * t.scale.x;
    const glm::vec3 c1 = glm::vec3(2.0f * (xy - wz), 1.0f - 2.0f * (xx + zz), 2.0f * (yz + wx)) * t.scale.y;
    const glm::vec3 c2 = glm::vec3(2.0f * (xz + wy), 2.0f * (yz - wx), 1.0f - 2.0f * (xx + yy)) * t.scale.z;
    const int p = parents[i];
    const glm::mat4& m = p < 0 ? root : out_model[static_cast<std::size_t>(p)];
    glm::mat4& o = out_model[i];
    o[0] = m[0] * c0.x + m[1] * c0.y + m[2] * c0.z;
    o[1] = m[0] * c1.x + m[1] * c1.y + m[2] * c1.z;
    o[2] = m[0] * c2.x + m[1] * c2.y + m[2] * c2.z;
    o[3] = m[0] * t.translation.x + m[1] * t.translation.y + m[2] * t.translation.z + m[3];
  }
  return true;
}

bool localToModel(std::span<const std::int16_t> parents, std::span<const Transform> local,
                  const Transform& root, std::span<Transform> out_model) {
  if (local.size() != parents.size() || out_model.size() != parents.size() ||
      !validParents(parents)) {
    return false;
  }
  for (std::size_t i = 0; i < parents.size(); ++i) {
    const int p = parents[i];
    out_model[i] = compose(p < 0 ? root : out_model[static_cast<std::size_t>(p)], local[i]);
  }
  return true;
}

}  // namespace anima::body
