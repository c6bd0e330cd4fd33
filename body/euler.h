// Euler (Tait-Bryan) angle conversions with an explicit axis order.
//
// EulerOrder names the matrix product from left to right: EulerOrder::XYZ means
//   R = Rx(angles.x) * Ry(angles.y) * Rz(angles.z)
// i.e. intrinsic rotations about X, then the new Y, then the newest Z (equivalently extrinsic
// rotations about fixed Z, then Y, then X). angles[0] belongs to the first-named axis,
// angles[1] to the middle axis, angles[2] to the last; all in radians.
//
// Gimbal lock: when the middle angle is +-pi/2, the first and last axes coincide, one degree of
// freedom is lost and only the sum or difference of the outer angles is determined.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace anima::body {

enum class EulerOrder : unsigned char { XYZ, XZY, YXZ, YZX, ZXY, ZYX };

// Axis indices (0 = X, 1 = Y, 2 = Z) of an order, first to last.
glm::ivec3 eulerAxes(EulerOrder order);

// Rotation of angles (radians) composed in `order`.
glm::quat quatFromEuler(const glm::vec3& angles_rad, EulerOrder order);

// Angles (radians) such that quatFromEuler(result, order) reproduces q. The middle angle is in
// [-pi/2, pi/2], the outer ones in (-pi, pi]. In gimbal lock (|cos(middle)| < ~1e-3) the last angle
// is set to 0 and the first absorbs the whole rotation about the aligned axes; *out_gimbal_locked
// (when non-null) tells the caller that the answer is one of infinitely many.
glm::vec3 eulerFromQuat(const glm::quat& q, EulerOrder order, bool* out_gimbal_locked = nullptr);

}  // namespace anima::body
