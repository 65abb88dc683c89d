#include <gtest/gtest.h>

#include "kousen/math/transform.h"

namespace kousen {
namespace {

TEST(Transform, StepsApplyInOrder) {
  // scale 2, then rotate 90° about y, then translate: (1,0,0) → (2,0,0) → (0,0,−2) → (1,0,−2).
  const Transform t = Transform::scale(Vec3{2})
                          .then(Transform::rotate({0, 1, 0}, 90))
                          .then(Transform::translate({1, 0, 0}));
  const Vec3 p = t.point({1, 0, 0});
  EXPECT_NEAR(p.x, 1, 1e-6);
  EXPECT_NEAR(p.y, 0, 1e-6);
  EXPECT_NEAR(p.z, -2, 1e-6);
  EXPECT_NEAR(t.vector({1, 0, 0}).z, -2, 1e-6);  // vectors ignore the translation
}

TEST(Transform, NormalsStayPerpendicularUnderNonUniformScale) {
  const Transform t = Transform::scale({1, 4, 1});
  const Vec3 tangent = t.vector(normalize(Vec3{1, -1, 0}));
  const Vec3 n = t.normal(normalize(Vec3{1, 1, 0}));
  EXPECT_NEAR(dot(tangent, n), 0, 1e-6);
}

TEST(Transform, InverseOfAGeneralMatrix) {
  Matrix4 m = Matrix4::identity();
  m.m[0][1] = 2, m.m[1][2] = -3, m.m[2][3] = 5, m.m[2][0] = 0.5f;
  Matrix4 inv;
  ASSERT_TRUE(m.inverse(&inv));
  const Matrix4 id = m * inv;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(id.m[i][j], i == j ? 1 : 0, 1e-5);
  Matrix4 singular;  // all zero
  EXPECT_FALSE(singular.inverse(&inv));
}

}  // namespace
}  // namespace kousen
