// Motion blur (Cook's distributed ray tracing over time): a sphere moving during the shutter
// covers each pixel for the fraction of the shutter it spends in front of it.

#include <gtest/gtest.h>

#include <cmath>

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
    EXPECT_NEAR(img.at(column, row).x, t1 - t0, 0.04f) << "x = " << x;
  }
}

TEST(MotionBlur, StillScenesDrawNoTimes) {
  const Scene still = test::sceneFromJson(R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"diffuse": 1}}]})");
  EXPECT_FALSE(still.hasMotion);
}

}  // namespace
}  // namespace kousen
