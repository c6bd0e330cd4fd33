#include <doctest/doctest.h>

#include <initializer_list>

#include "body/euler.h"
#include "body/transform.h"
#include "body/dual_quat.h"
#include "test_util.h"

using namespace anima::body;
using anima::body::test::deg;
using anima::body::test::rotationDistance;

TEST_SUITE("body") {

TEST_CASE("eulerRoundTripsInEveryOrderAwayFromGimbalLock") {
  const EulerOrder orders[] = {EulerOrder::XYZ, EulerOrder::XZY, EulerOrder::YXZ,
                               EulerOrder::YZX, EulerOrder::ZXY, EulerOrder::ZYX};
  const glm::vec3 angles(deg(30), deg(-50), deg(120));
  for (EulerOrder o : orders) {
    bool locked = true;
    const glm::vec3 back = eulerFromQuat(quatFromEuler(angles, o), o, &locked);
    CHECK_FALSE(locked);
    CHECK(glm::length(back - angles) < 1e-4f);
  }
}

TEST_CASE("eulerOrderNamesTheMatrixProductLeftToRight") {
  const glm::vec3 a(deg(10), deg(20), deg(30));
  const glm::quat xyz = glm::angleAxis(a.x, glm::vec3(1, 0, 0)) *
                        glm::angleAxis(a.y, glm::vec3(0, 1, 0)) *
                        glm::angleAxis(a.z, glm::vec3(0, 0, 1));
  CHECK(rotationDistance(quatFromEuler(a, EulerOrder::XYZ), xyz) < 1e-5f);
  const glm::quat zyx = glm::angleAxis(a.x, glm::vec3(0, 0, 1)) *
                        glm::angleAxis(a.y, glm::vec3(0, 1, 0)) *
                        glm::angleAxis(a.z, glm::vec3(1, 0, 0));
  CHECK(rotationDistance(quatFromEuler(a, EulerOrder::ZYX), zyx) < 1e-5f);
  // Order matters: the same angles in another order give another rotation.
  CHECK(rotationDistance(xyz, zyx) > 0.1f);
}

// The lecture's example: R = Ry(beta) Rx(alpha) Rz(gamma) with alpha = 90 degrees.
TEST_CASE("gimbalLockAtMiddleAngle90DegreesLosesOneDegreeOfFreedom") {
  const EulerOrder o = EulerOrder::YXZ;
  const float beta = deg(25), gamma = deg(40);
  const glm::quat q = quatFromEuler({beta, deg(90), gamma}, o);

  // Two axes align: shifting beta and gamma together by the same amount gives the same rotation,
  // so only beta - gamma is determined (one DOF lost).
  for (float delta : {deg(10), deg(-35), deg(70)}) {
    CHECK(rotationDistance(quatFromEuler({beta + delta, deg(90), gamma + delta}, o), q) < 1e-5f);
  }
  // Changing beta alone or gamma alone moves along the same axis: their effects are parallel.
  const glm::quat dq_beta = quatFromEuler({beta + deg(5), deg(90), gamma}, o) * glm::conjugate(q);
  const glm::quat dq_gamma = quatFromEuler({beta, deg(90), gamma - deg(5)}, o) * glm::conjugate(q);
  CHECK(rotationDistance(dq_beta, dq_gamma) < 1e-5f);

  // Recovering the angles is not unique: the answer differs from the input but rebuilds q.
  bool locked = false;
  const glm::vec3 back = eulerFromQuat(q, o, &locked);
  CHECK(locked);
  CHECK(back.y == doctest::Approx(deg(90)).epsilon(1e-3));
  CHECK(glm::length(back - glm::vec3(beta, deg(90), gamma)) > 0.1f);
  CHECK(rotationDistance(quatFromEuler(back, o), q) < 1e-3f);

  // Away from 90 degrees both outer angles are recovered.
  const glm::vec3 free_angles(beta, deg(60), gamma);
  const glm::vec3 back_free = eulerFromQuat(quatFromEuler(free_angles, o), o, &locked);
  CHECK_FALSE(locked);
  CHECK(glm::length(back_free - free_angles) < 1e-4f);
}

TEST_CASE("gimbalLockAtMinus90DegreesAlsoReported") {
  bool locked = false;
  const glm::quat q = quatFromEuler({deg(10), deg(-90), deg(20)}, EulerOrder::XYZ);
  const glm::vec3 back = eulerFromQuat(q, EulerOrder::XYZ, &locked);
  CHECK(locked);
  CHECK(rotationDistance(quatFromEuler(back, EulerOrder::XYZ), q) < 1e-3f);
}

TEST_CASE("transformComposeMatchesMatrixProduct") {
  Transform a{{1, 2, 3}, glm::angleAxis(0.7f, glm::normalize(glm::vec3(1, 1, 0))), glm::vec3(2.0f)};
  Transform b{{-0.5f, 0.25f, 4}, glm::angleAxis(-1.1f, glm::vec3(0, 0, 1)), glm::vec3(1.0f)};
  const glm::mat4 m = toMatrix(a) * toMatrix(b);
  const glm::mat4 c = toMatrix(compose(a, b));
  for (int i = 0; i < 4; ++i) CHECK(glm::length(m[i] - c[i]) < 1e-4f);
  const glm::vec3 p(0.3f, -2, 1);
  CHECK(glm::length(transformPoint(inverse(a), transformPoint(a, p)) - p) < 1e-4f);
}

TEST_CASE("rotationBetweenHandlesOppositeAndZeroVectors") {
  const glm::quat q = rotationBetween({1, 0, 0}, {-1, 0, 0});
  CHECK(glm::length(q * glm::vec3(1, 0, 0) - glm::vec3(-1, 0, 0)) < 1e-5f);
  const glm::quat z = rotationBetween({0, 0, 0}, {1, 0, 0});
  CHECK(z.w == 1.0f);
}

TEST_CASE("dualQuatRoundTripsARigidTransform") {
  const glm::quat r = glm::angleAxis(1.2f, glm::normalize(glm::vec3(0.2f, 1, -0.4f)));
  const glm::vec3 t(0.5f, -1.0f, 2.0f);
  const DualQuat dq = DualQuat::fromRigid(r, t);
  CHECK(glm::length(translationOf(dq) - t) < 1e-5f);
  const glm::vec3 p(1, 2, 3);
  CHECK(glm::length(transformPoint(dq, p) - (r * p + t)) < 1e-5f);
  const DualQuat from_m = DualQuat::fromMatrix(toMatrix(dq));
  CHECK(glm::length(transformPoint(from_m, p) - transformPoint(dq, p)) < 1e-4f);
  const DualQuat two = dq * dq;
  CHECK(glm::length(transformPoint(two, p) - transformPoint(dq, transformPoint(dq, p))) < 1e-4f);
}

}  // TEST_SUITE
