// Euler angle conversions for all six Tait-Bryan orders (Shoemake, "Euler angle conversion",
// Graphics Gems IV, 1994: one routine parameterised by axis permutation and parity).
#include "body/euler.h"

#include <cmath>

namespace anima::body {

glm::ivec3 eulerAxes(EulerOrder order) {
  switch (order) {
    case EulerOrder::XYZ: return {0, 1, 2};
    case EulerOrder::XZY: return {0, 2, 1};
    case EulerOrder::YXZ: return {1, 0, 2};
    case EulerOrder::YZX: return {1, 2, 0};
    case EulerOrder::ZXY: return {2, 0, 1};
    case EulerOrder::ZYX: return {2, 1, 0};
  }
  return {0, 1, 2};
}

namespace {

glm::quat axisRotation(int axis, float angle) {
  const float h = 0.5f * angle;
  glm::quat q(std::cos(h), 0.0f, 0.0f, 0.0f);
  q[axis] = std::sin(h);  // glm::quat indexes x, y, z, w
  return q;
}

}  // namespace

glm::quat quatFromEuler(const glm::vec3& angles_rad, EulerOrder order) {
  const glm::ivec3 ax = eulerAxes(order);
  return axisRotation(ax[0], angles_rad[0]) * axisRotation(ax[1], angles_rad[1]) *
         axisRotation(ax[2], angles_rad[2]);
}

glm::vec3 eulerFromQuat(const glm::quat& q, EulerOrder order, bool* out_gimbal_locked) {
  const glm::ivec3 ax = eulerAxes(order);
  const int i = ax[0], j = ax[1], k = ax[2];
  // +1 for cyclic orders (XYZ, YZX, ZXY), -1 for the others.
  const float s = ((j - i + 3) % 3 == 1) ? 1.0f : -1.0f;
  const glm::mat3 g = glm::mat3_cast(glm::normalize(q));
  auto m = [&g](int row, int col) { return g[col][row]; };  // glm is column-major

  const float sin_b = glm::clamp(s * m(i, k), -1.0f, 1.0f);
  glm::vec3 out;
  out[1] = std::asin(sin_b);
  const bool locked = std::fabs(sin_b) > 0.999999f;
  if (!locked) {
    out[0] = std::atan2(-s * m(j, k), m(k, k));
    out[2] = std::atan2(-s * m(i, j), m(i, i));
  } else {
    // Column j of R_i(a) R_j(b) is R_i(a) e_j: only a (the aligned-axes rotation) is recoverable.
    out[0] = std::atan2(s * m(k, j), m(j, j));
    out[2] = 0.0f;
  }
  if (out_gimbal_locked) *out_gimbal_locked = locked;
  return out;
}

}  // namespace anima::body
