// Transforms that move over the shutter: exact at both ends, rotations interpolated as
// rotations (lengths kept, the halfway turn is half the angle), stretches linearly, and the
// swept box of a moving instance holding every placement of its mesh.

#include <gtest/gtest.h>

#include <random>

#include "kousen/accel/mesh_shape.h"
#include "kousen/geometry/instance.h"
#include "kousen/math/animated_transform.h"

namespace kousen {
namespace {

void expectNear(const Vec3& a, const Vec3& b, float tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

const Vec3 kY{0, 1, 0};

TEST(AnimatedTransform, EndsAreTheGivenTransforms) {
  const Transform a = Transform::scale({1, 2, 3}).then(Transform::rotate({1, 1, 0}, 30));
  const Transform b = Transform::rotate({0, 0, 1}, 170).then(Transform::translate({4, 5, 6}));
  const AnimatedTransform m(a, b);
  for (const Vec3& p : {Vec3{1, 0, 0}, Vec3{-2, 3, 0.5f}}) {
    EXPECT_EQ(m.at(0).point(p), a.point(p));
    EXPECT_EQ(m.at(1).point(p), b.point(p));
    expectNear(m.at(1e-7f).point(p), a.point(p), 1e-5f);
  }
}

TEST(AnimatedTransform, RotationsTurnAtAConstantRateWithoutShrinking) {
  const AnimatedTransform m(Transform(),
                            Transform::rotate(kY, 90).then(Transform::translate({2, 0, 0})));
  for (float t : {0.25f, 0.5f, 0.75f}) {
    const Transform expected =
        Transform::rotate(kY, 90 * t).then(Transform::translate({2 * t, 0, 0}));
    for (const Vec3& p : {Vec3{1, 0, 0}, Vec3{0.3f, -2, 1}}) {
      expectNear(m.at(t).point(p), expected.point(p), 1e-5f);
      // Lerping the matrices instead would put (1, 0, 0) at distance 0.707 halfway.
      EXPECT_NEAR(length(m.at(t).point(p) - m.at(t).point({})), length(p), 1e-5f);
    }
  }
  // The shorter way round: from +170° to −170° about z is 20°, not 340°.
  const AnimatedTransform wrap(Transform::rotate({0, 0, 1}, 170),
                               Transform::rotate({0, 0, 1}, -170));
  expectNear(wrap.at(0.5f).point({1, 0, 0}), {-1, 0, 0}, 1e-5f);
}

TEST(AnimatedTransform, StretchesInterpolateLinearly) {
  const AnimatedTransform m(Transform::scale({1, 1, 1}), Transform::scale({3, 1, 0.5f}));
  expectNear(m.at(0.5f).point({1, 1, 1}), {2, 1, 0.75f}, 1e-5f);
  // A mirrored object stays mirrored in between.
  const AnimatedTransform mirrored(Transform::scale({-1, 1, 1}),
                                   Transform::scale({-1, 1, 1}).then(Transform::rotate(kY, 60)));
  EXPECT_TRUE(mirrored.at(0.5f).swapsHandedness());
  expectNear(mirrored.at(0.5f).point({1, 0, 0}), Transform::rotate(kY, 30).point({-1, 0, 0}),
             1e-5f);
}

TEST(AnimatedTransform, SweptBoxHoldsTheMeshAtEveryTime) {
  auto mesh = std::make_shared<TriangleMesh>();
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < 300; ++i) mesh->positions.push_back({u(rng) + 3, u(rng), u(rng) * 0.2f});
  for (uint32_t i = 0; i + 2 < 300; i += 3)
    mesh->indices.insert(mesh->indices.end(), {i, i + 1, i + 2});
  const MeshShape shape(mesh);
  const Transform a = Transform::rotate({0.2f, 1, 0.1f}, -80);
  const Transform b = Transform::scale({2, 0.5f, 1})
                          .then(Transform::rotate({0, 1, 0}, 100))
                          .then(Transform::translate({1, 7, -2}));
  const AnimatedTransform motion(a, b);
  const Instance moving(shape, motion);
  const Bounds3 box = moving.bounds();
  std::uniform_real_distribution<float> time(0, 1);
  for (int i = 0; i < 2000; ++i) {
    const Transform at = motion.at(time(rng));
    for (const Vec3& p : mesh->positions) ASSERT_TRUE(box.contains(at.point(p)));
  }
}

}  // namespace
}  // namespace kousen
