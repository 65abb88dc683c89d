#include <gtest/gtest.h>

#include "kousen/camera/camera.h"

namespace kousen {
namespace {

void expectVec(const Vec3& got, const Vec3& want, float tol = 1e-5f) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

// The lecture's set-up: eye at the origin looking down −z, window (−1, 1) × (−0.75, 0.75) at h = 2.
const ScreenWindow kWindow{-1, 1, -0.75f, 0.75f, 2};

TEST(Camera, ScreenMappingGivesTheLectureDirections) {
  Camera cam({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, kWindow, 640, 480);
  expectVec(cam.direction(0, 0), {-1, -0.75f, -2});    // (xi, yi) = (xo, yo): bottom left
  expectVec(cam.direction(640, 480), {1, 0.75f, -2});  // top right
  expectVec(cam.direction(320, 240), {0, 0, -2});      // centre: Do = (0, 0, −h)
  // xs = (right − left)/w · (xi − xo) + left
  expectVec(cam.direction(160, 120), {-0.5f, -0.375f, -2});
}

TEST(Camera, ViewRotationFollowsTheLectureAxes) {
  // V along +x, U up: z' = −V/|V| = (−1,0,0), x' = U×z'/|U×z'| = (0,0,1), y' = z'×x' = (0,1,0).
  Camera cam({1, 2, 3}, {5, 0, 0}, {0, 1, 0}, kWindow, 640, 480);
  expectVec(cam.axisZ(), {-1, 0, 0});
  expectVec(cam.axisX(), {0, 0, 1});
  expectVec(cam.axisY(), {0, 1, 0});
  expectVec(cam.direction(320, 240), {2, 0, 0});      // D = R·(0, 0, −h) points along V
  expectVec(cam.direction(640, 480), {2, 0.75f, 1});  // right is +z, up is +y
}

TEST(Camera, UpNeedNotBePerpendicular) {
  Camera cam({0, 0, 0}, {0, -1, -1}, {0, 1, 0}, kWindow, 64, 48);
  EXPECT_NEAR(dot(cam.axisX(), cam.axisY()), 0, 1e-6);
  EXPECT_NEAR(dot(cam.axisY(), cam.axisZ()), 0, 1e-6);
  EXPECT_GT(cam.axisY().y, 0);  // still upright
}

TEST(Camera, RowZeroIsTheTopAndSppOneHitsPixelCentres) {
  Camera cam({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, kWindow, 4, 2);
  const Ray topLeft = cam.pixelRay(0, 0, {0.5f, 0.5f});
  // Pixel (0, 0) spans xi in [0, 1], yi in [1, 2]: its centre maps to (−0.75, 0.375).
  expectVec(topLeft.d, normalize(Vec3{-0.75f, 0.375f, -2}));
  expectVec(topLeft.o, {0, 0, 0});
  const Ray bottomRight = cam.pixelRay(3, 1, {0.5f, 0.5f});
  expectVec(bottomRight.d, normalize(Vec3{0.75f, -0.375f, -2}));
}

TEST(Camera, FovWindowMatchesTheAspect) {
  const ScreenWindow w = ScreenWindow::fromFov(90, 2);
  EXPECT_NEAR(w.top, 1, 1e-6);
  EXPECT_NEAR(w.right, 2, 1e-6);
  EXPECT_EQ(w.distance, 1);
}

}  // namespace
}  // namespace kousen
