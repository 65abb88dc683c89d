#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "kousen/geometry/triangle.h"

namespace kousen {
namespace {

const Vec3 P0{0, 0, 0}, P1{1, 0, 0}, P2{0, 1, 0};

std::optional<ShapeHit> shoot(float x, float y) {
  return intersectTriangle({{x, y, 1}, {0, 0, -1}}, P0, P1, P2);
}

TEST(Triangle, ExactTAndBarycentricsAtAKnownPoint) {
  auto h = shoot(0.25f, 0.5f);
  ASSERT_TRUE(h);
  EXPECT_FLOAT_EQ(h->t, 1.0f);
  EXPECT_FLOAT_EQ(h->u, 0.25f);  // P = (1−u−v)·P0 + u·P1 + v·P2
  EXPECT_FLOAT_EQ(h->v, 0.5f);
}

TEST(Triangle, EdgesAndVerticesCountAsInside) {
  for (auto [x, y] : {std::pair{0.5f, 0.0f},
                      {0.0f, 0.5f},
                      {0.5f, 0.5f},
                      {0.0f, 0.0f},
                      {1.0f, 0.0f},
                      {0.0f, 1.0f}})
    EXPECT_TRUE(shoot(x, y)) << x << "," << y;
}

TEST(Triangle, JustOutsideEachEdgeMisses) {
  EXPECT_FALSE(shoot(0.5f, -1e-4f));
  EXPECT_FALSE(shoot(-1e-4f, 0.5f));
  EXPECT_FALSE(shoot(0.5f + 1e-4f, 0.5f + 1e-4f));
  EXPECT_FALSE(shoot(2, 2));
}

TEST(Triangle, ParallelAndBehindAreMisses) {
  EXPECT_FALSE(intersectTriangle({{0.2f, 0.2f, 1}, {1, 0, 0}}, P0, P1, P2));
  EXPECT_FALSE(intersectTriangle({{0.2f, 0.2f, 0}, {1, 1, 0}}, P0, P1, P2));  // in the plane
  EXPECT_FALSE(intersectTriangle({{0.2f, 0.2f, -1}, {0, 0, -1}}, P0, P1, P2));
}

TEST(Triangle, HitsFromBothSides) {
  auto h = intersectTriangle({{0.2f, 0.2f, -2}, {0, 0, 1}}, P0, P1, P2);
  ASSERT_TRUE(h);
  EXPECT_FLOAT_EQ(h->t, 2.0f);
}

TEST(Triangle, RandomHitPointsLieOnTheTriangle) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-2, 2);
  for (int i = 0; i < 10000; ++i) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    const Ray ray{{u(rng), u(rng), u(rng) + 5}, {u(rng) * 0.1f, u(rng) * 0.1f, -1}};
    auto h = intersectTriangle(ray, a, b, c);
    if (!h) continue;
    const Vec3 onRay = ray.at(h->t);
    const Vec3 onTri = (1 - h->u - h->v) * a + h->u * b + h->v * c;
    EXPECT_LT(length(onRay - onTri), 1e-4f);
  }
}

TEST(Triangle, InterpolatesVertexNormalsAndUvs) {
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->positions = {P0, P1, P2};
  mesh->normals = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  mesh->uvs = {{0, 0}, {1, 0}, {0, 1}};
  mesh->indices = {0, 1, 2};
  Triangle tri(mesh, 0);
  const Ray ray{{0.25f, 0.5f, 1}, {0, 0, -1}};
  auto h = tri.intersect(ray);
  ASSERT_TRUE(h);
  const SurfaceInteraction si = tri.surface(ray, *h, true);
  const Vec3 expected =
      normalize(Vec3{0.25f, 0.5f, 1});  // 0.25·(0,0,1) + 0.25·(1,0,1) + 0.5·(0,1,1)
  EXPECT_NEAR(si.ns.x, expected.x, 1e-6);
  EXPECT_NEAR(si.ns.y, expected.y, 1e-6);
  EXPECT_NEAR(si.ns.z, expected.z, 1e-6);
  EXPECT_FLOAT_EQ(si.uv.x, 0.25f);
  EXPECT_FLOAT_EQ(si.uv.y, 0.5f);
  EXPECT_NEAR(si.ng.z, 1.0f, 1e-6);  // the face normal V1×V2
}

TEST(Triangle, DegenerateIsDetected) {
  TriangleMesh mesh;
  mesh.positions = {P0, P1, {2, 0, 0}};
  mesh.indices = {0, 1, 2};
  EXPECT_TRUE(mesh.isDegenerate(0));
  EXPECT_FALSE(intersectTriangle({{0.5f, 0, 1}, {0, 0, -1}}, P0, P1, {2, 0, 0}));
}

}  // namespace
}  // namespace kousen
