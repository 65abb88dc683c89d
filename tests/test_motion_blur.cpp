// Motion blur (Cook's distributed ray tracing over time): a sphere moving during the shutter
// covers each pixel for the fraction of the shutter it spends in front of it; so does a moving
// (sliding, turning) instance of a mesh.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "test_util.h"

namespace kousen {
namespace {

TEST(MotionBlur, PixelsSeeTheFractionOfTheShutterTheBallCoversThem) {
  // Nearly orthographic: far away and narrow, the screen spanning x ∈ [−2, 2], y ∈ [−0.4, 0.4]
  // at the ball. The ball (radius ½, luminous) moves from x = −1 to x = 1.
  const int width = 40, height = 8;
  const Scene scene = test::sceneFromJson(R"({
    "camera": {"eye": [0, 0, 500], "look_at": [0, 0, 0], "fov": 0.0916732},
    "image": {"width": 40, "height": 8, "spp": 256},
    "objects": [{"type": "sphere", "center": [-1, 0, 0], "center_end": [1, 0, 0], "radius": 0.5,
                 "material": {"diffuse": 0, "emission": 1}}]})");
  ASSERT_TRUE(scene.hasMotion);
  const Image img = test::renderWhitted(scene).image;
  const int row = height / 2;  // its centre is y = −0.05
  const float y = -0.05f, halfChord = std::sqrt(0.25f - y * y);
  for (int column = 0; column < width; ++column) {
    const float x = -2 + 4 * (column + 0.5f) / width;
    // The centre −1 + 2t is within halfChord of x for t in an interval of [0, 1].
    const float t0 = std::clamp((x - halfChord + 1) / 2, 0.0f, 1.0f);
    const float t1 = std::clamp((x + halfChord + 1) / 2, 0.0f, 1.0f);
    EXPECT_NEAR(img.at(column, row).r, t1 - t0, 0.04f) << "x = " << x;
  }
}

// A moving instance of an emissive square (side 0.6, in the z = 0 plane): each pixel against
// the fraction of (pixel area × shutter) that the square covers, counted by brute force.
void expectCoverage(const std::string& transforms,
                    const std::function<Vec3(Vec3, float)>& toLocal) {
  const auto obj =
      test::writeTemp("MotionBlur", "square.obj",
                      "v -0.3 -0.3 0\nv 0.3 -0.3 0\nv 0.3 0.3 0\nv -0.3 0.3 0\nf 1 2 3 4\n");
  const Scene scene = test::sceneFromJson(fmt::format(R"({{
    "camera": {{"eye": [0, 0, 500], "look_at": [0, 0, 0], "fov": 0.0916732}},
    "image": {{"width": 40, "height": 8, "spp": 256}},
    "meshes": {{"square": {{"file": "{}"}}}},
    "objects": [{{"type": "instance", "of": "square", {},
                 "material": {{"diffuse": 0, "emission": 1, "emission_sides": "both"}}}}]}})",
                                                      obj.string(), transforms));
  ASSERT_TRUE(scene.hasMotion);
  const Image img = test::renderWhitted(scene).image;
  constexpr int kGrid = 12, kTimes = 120;
  for (int row = 0; row < 8; ++row)
    for (int column = 0; column < 40; ++column) {
      int inside = 0;
      for (int i = 0; i < kGrid; ++i)
        for (int j = 0; j < kGrid; ++j)
          for (int k = 0; k < kTimes; ++k) {
            const Vec3 p{-2 + 0.1f * (column + (i + 0.5f) / kGrid),
                         0.4f - 0.1f * (row + (j + 0.5f) / kGrid), 0};
            const Vec3 q = toLocal(p, (k + 0.5f) / kTimes);
            inside += std::abs(q.x) <= 0.3f && std::abs(q.y) <= 0.3f;
          }
      const float expected = float(inside) / (kGrid * kGrid * kTimes);
      EXPECT_NEAR(img.at(column, row).r, expected, 0.04f) << "column " << column << ", row " << row;
    }
}

TEST(MotionBlur, MovingInstancesCoverPixelsForTheirShareOfTheShutter) {
  // Sliding from x = −1 to x = 1.
  expectCoverage(
      R"("transform": [{"translate": [-1, 0, 0]}], "transform_end": [{"translate": [1, 0, 0]}])",
      [](Vec3 p, float t) {
        return p - Vec3{-1 + 2 * t, 0, 0};
      });
  // Turning a quarter turn about the view axis while sliding from x = −0.5 to 0.5.
  expectCoverage(
      R"("transform": [{"translate": [-0.5, 0, 0]}],
         "transform_end": [{"rotate": {"axis": [0, 0, 1], "degrees": 90}}, {"translate": [0.5, 0, 0]}])",
      [](Vec3 p, float t) {
        const Vec3 d = p - Vec3{-0.5f + t, 0, 0};
        const float a = -std::numbers::pi_v<float> / 2 * t;  // undo the turn
        return Vec3{d.x * std::cos(a) - d.y * std::sin(a), d.x * std::sin(a) + d.y * std::cos(a),
                    0};
      });
}

TEST(MotionBlur, StillScenesDrawNoTimes) {
  const Scene still = test::sceneFromJson(R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"diffuse": 1}}]})");
  EXPECT_FALSE(still.hasMotion);
}

}  // namespace
}  // namespace kousen
