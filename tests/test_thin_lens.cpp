// Depth of field (Cook's distributed ray tracing over the lens): aperture 0 is the pinhole, a
// point in the focal plane stays sharp, and one off it spreads over the circle of confusion.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kousen/camera/camera.h"
#include "kousen/sampling/sampler.h"
#include "kousen/sampling/warp.h"
#include "test_util.h"

namespace kousen {
namespace {

TEST(ThinLens, ApertureZeroIsThePinholeBitForBit) {
  const ScreenWindow w = ScreenWindow::fromFov(40, 1.5f);
  const Camera pinhole({1, 2, 3}, {0.2f, -0.1f, -1}, {0, 1, 0}, w, 30, 20);
  const Camera lens({1, 2, 3}, {0.2f, -0.1f, -1}, {0, 1, 0}, w, 30, 20, {0, 7});
  for (int k = 0; k < 100; ++k) {
    const Vec2 offset{float(k % 10) / 10, float(k / 10) / 10}, onLens{0.9f - offset.y, offset.x};
    const Ray a = pinhole.pixelRay(k % 30, k % 20, offset),
              b = lens.pixelRay(k % 30, k % 20, offset, onLens);
    EXPECT_EQ(a.o, b.o);
    EXPECT_EQ(a.d, b.d);
  }
}

// A small self-luminous ball straight ahead at distance z, the lens of radius A focused at f:
// on the screen (distance 1) its blur disc has radius A·|z − f|/(z·f), plus the ball's own
// image radius r/z. Returns the image and the predicted radius in pixels.
std::pair<Image, float> blurredBall(float z, float focus, float aperture) {
  const int size = 64;
  const float fov = 20, r = 0.1f;
  const Scene scene = test::sceneFromJson(fmt::format(R"({{
    "camera": {{"eye": [0, 0, 0], "view": [0, 0, -1], "fov": {0}, "aperture": {1}, "focus_distance": {2}}},
    "image": {{"width": {3}, "height": {3}, "spp": 256}},
    "objects": [{{"type": "sphere", "center": [0, 0, {4}], "radius": {5},
                  "material": {{"diffuse": 0, "emission": 1}}}}]}})",
                                                      fov, aperture, focus, size, -z, r));
  const float pixelsPerUnit = size / (2 * std::tan(fov * std::numbers::pi_v<float> / 360));
  const float radius = (aperture * std::abs(z - focus) / (z * focus) + r / z) * pixelsPerUnit;
  return {test::renderWhitted(scene).image, radius};
}

// How far from the image centre light reaches, in pixels (to the far edge of lit pixels).
float litRadius(const Image& img) {
  float far = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y).r > 0)
        far = std::max(far, std::hypot(std::abs(x + 0.5f - img.width / 2.0f) + 0.5f,
                                       std::abs(y + 0.5f - img.height / 2.0f) + 0.5f));
  return far;
}

double total(const Image& img) {
  double sum = 0;
  for (const Rgb& p : img.pixels) sum += p.r;
  return sum;
}

TEST(ThinLens, OutOfFocusPointSpreadsOverTheCircleOfConfusion) {
  const auto [sharp, sharpRadius] = blurredBall(10, 10, 0.2f);
  const auto [pinhole, pinholeRadius] = blurredBall(10, 10, 0);
  const auto [blurred, blurRadius] = blurredBall(10, 5, 0.2f);
  ASSERT_GT(blurRadius, 2 * pinholeRadius);  // the case is meant to blur: 5.4 pixels, not 1.8
  EXPECT_LE(litRadius(sharp), sharpRadius + 1.5f);
  EXPECT_NEAR(litRadius(blurred), blurRadius, 1.0f);
  // The lens moves the ball's light around but neither adds nor loses any.
  EXPECT_NEAR(total(blurred) / total(pinhole), 1, 0.05);
  EXPECT_NEAR(total(sharp) / total(pinhole), 1, 0.05);
}

// The Phong lobe cosⁿ α, normalized, has E[cos α] = (n + 1)/(n + 2).
TEST(GlossyLobe, SamplesFollowTheCosinePowerDistribution) {
  const Vec3 axis = normalize(Vec3{0.3f, -0.5f, 0.8f});
  for (float n : {1.0f, 10.0f, 100.0f}) {
    double sum = 0;
    const int count = 16384;
    for (int i = 0; i < count; ++i) {
      Sampler s(7, uint32_t(i));
      const Vec3 w = cosinePowerLobe(axis, n, s.get2D());
      ASSERT_NEAR(length(w), 1, 1e-5f);
      sum += dot(w, axis);
    }
    EXPECT_NEAR(sum / count, (n + 1) / (n + 2), 2e-3) << "n = " << n;
  }
  EXPECT_NEAR(roughnessToExponent(1), 0, 1e-6f);  // roughness 1: the cosine lobe
}

// A small luminous ball seen only in a mirror floor (it is outside the view): a rough mirror
// spreads its reflection over more pixels, keeping (about) the same total light.
TEST(GlossyReflection, RoughMirrorBlursTheReflectionAndKeepsItsLight) {
  auto reflection = [](float roughness) {
    return test::renderWhitted(test::sceneFromJson(fmt::format(R"({{
      "camera": {{"eye": [0, 1, 3], "look_at": [0, 0, 0], "fov": 30}},
      "image": {{"width": 48, "height": 48, "spp": 64}},
      "objects": [{{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0],
                    "material": {{"diffuse": 0, "reflect": 1, "roughness": {0}}}}},
                  {{"type": "sphere", "center": [0, 1, -3], "radius": 0.15,
                    "material": {{"diffuse": 0, "emission": 1}}}}]}})",
                                                               roughness)))
        .image;
  };
  auto lit = [](const Image& img) {
    int n = 0;
    for (const Rgb& p : img.pixels) n += p.r > 0.01f;
    return n;
  };
  const Image sharp = reflection(0), rough = reflection(0.15f);
  EXPECT_GT(lit(rough), 3 * lit(sharp)) << lit(rough) << " vs " << lit(sharp);
  EXPECT_NEAR(total(rough) / total(sharp), 1, 0.1);
}

}  // namespace
}  // namespace kousen
