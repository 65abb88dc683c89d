#include <gtest/gtest.h>

#include "kousen/geometry/plane.h"

namespace kousen {
namespace {

TEST(Plane, HitAtKnownT) {
  Plane p({0, -1, 0}, {0, 2, 0});
  const Ray ray{{0, 1, 0}, {0, -1, 0}};
  auto h = p.intersect(ray);
  ASSERT_TRUE(h);
  EXPECT_FLOAT_EQ(h->t, 2.0f);
  const auto si = p.surface(ray, *h, true);
  EXPECT_FLOAT_EQ(si.p.y, -1.0f);
  EXPECT_FLOAT_EQ(si.ng.y, 1.0f);
}

TEST(Plane, ParallelAndAwayAreMisses) {
  Plane p({0, 0, 0}, {0, 1, 0});
  EXPECT_FALSE(p.intersect({{0, 1, 0}, {1, 0, 0}}));
  EXPECT_FALSE(p.intersect({{0, 1, 0}, {0, 1, 0}}));
}

}  // namespace
}  // namespace kousen
