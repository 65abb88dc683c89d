// Analytic pixel values of the Whitted integrator: one pixel looking straight at a unit sphere,
// so the visible point is (0, 0, 1) with normal N = (0, 0, 1) = V (towards the eye).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kousen/light/light.h"
#include "test_util.h"

namespace kousen {
namespace {

using test::renderWhitted;
using test::sceneFromJson;

std::string onePixelScene(const std::string& material, const std::string& lights,
                          const std::string& extraObjects = "", const std::string& extra = "") {
  return fmt::format(R"({{
    "camera": {{"eye": [0, 0, 5], "view": [0, 0, -1], "fov": 1}},
    "image": {{"width": 1, "height": 1}},
    "background": [0.2, 0.3, 0.5], "ambient": [0.1, 0.2, 0.3] {3},
    "lights": [{1}],
    "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {0}}} {2}]
  }})",
                     material, lights, extraObjects, extra);
}

Rgb pixel(const std::string& json, RayCounts* counts = nullptr) {
  const RenderResult r = renderWhitted(sceneFromJson(json));
  if (counts) *counts = r.rays;
  return r.image.at(0, 0);
}

void expectRgb(const Rgb& got, const Rgb& want, float tol = 1e-5f) {
  EXPECT_NEAR(got.r, want.r, tol);
  EXPECT_NEAR(got.g, want.g, tol);
  EXPECT_NEAR(got.b, want.b, tol);
}

const char* kRed = R"({"diffuse": [0.8, 0.1, 0.1], "specular": [0.3, 0.3, 0.3], "shininess": 60})";

TEST(Whitted, HeadOnLightGivesAmbientPlusDiffusePlusSpecular) {
  // N·L = 1 and R·V = 1: I = k_a·I_a + I_L·(k_d + k_s).
  const Rgb c = pixel(
      onePixelScene(kRed, R"({"type": "directional", "direction": [0, 0, -1], "intensity": 0.5})"));
  expectRgb(c, Rgb{0.8f, 0.1f, 0.1f} * Rgb{0.1f, 0.2f, 0.3f} + 0.5f * Rgb{1.1f, 0.4f, 0.4f});
}

TEST(Whitted, ObliqueLightFollowsLambertAndPhong) {
  const float a = 0.6f;  // light 0.6 rad off the normal, in the xz plane
  const std::string light =
      fmt::format(R"({{"type": "directional", "direction": [{}, 0, {}], "intensity": 1}})",
                  -std::sin(a), -std::cos(a));
  const Rgb c = pixel(onePixelScene(kRed, light));
  // R = reflect(−L, N) makes angle a with V too: specular k_s·cos(a)^n.
  const Rgb want = Rgb{0.8f, 0.1f, 0.1f} * Rgb{0.1f, 0.2f, 0.3f} +
                   Rgb{0.8f, 0.1f, 0.1f} * std::cos(a) + Rgb{0.3f} * std::pow(std::cos(a), 60.0f);
  expectRgb(c, want);
}

TEST(Whitted, PointLightAttenuation) {
  // Light 3 units from the visible point, inverse-square: intensity 9 / 3² = 1.
  const Rgb c = pixel(onePixelScene(
      R"({"diffuse": 0.5})",
      R"({"type": "point", "position": [0, 0, 4], "intensity": 9, "attenuation": [0, 0, 1]})"));
  expectRgb(c, Rgb{0.5f} * Rgb{0.1f, 0.2f, 0.3f} + Rgb{0.5f});
}

TEST(Whitted, PointShadowedFromEveryLightIsExactlyAmbient) {
  const std::string lights =
      R"({"type": "point", "position": [0, 0, 10], "intensity": 1},
         {"type": "directional", "direction": [0, 0, -1], "intensity": 1})";
  // A wall between the sphere and both lights, behind the eye (the eye looks away from it).
  const std::string wall =
      R"(, {"type": "triangle", "vertices": [[-50, -50, 7], [50, -50, 7], [0, 50, 7]], "material": {"diffuse": 0.5}})";
  const Rgb c = pixel(onePixelScene(kRed, lights, wall));
  const Rgb ambient = Rgb{0.8f, 0.1f, 0.1f} * Rgb{0.1f, 0.2f, 0.3f};
  EXPECT_EQ(c, ambient);
}

TEST(Whitted, SeeThroughOccluderFiltersTheShadowRay) {
  const std::string light = R"({"type": "directional", "direction": [0, 0, -1], "intensity": 1})";
  const std::string filter =
      R"(, {"type": "triangle", "vertices": [[-50, -50, 7], [50, -50, 7], [0, 50, 7]],
            "material": {"diffuse": 0.5, "transparency": [0.5, 0.25, 1]}})";
  const Rgb c = pixel(onePixelScene(R"({"diffuse": 0.5})", light, filter));
  expectRgb(c, Rgb{0.5f} * Rgb{0.1f, 0.2f, 0.3f} + Rgb{0.5f} * Rgb{0.5f, 0.25f, 1});
}

TEST(Whitted, MirrorShowsWhatIsReflected) {
  // The centre ray comes straight back to the eye and sees the background.
  const Rgb c = pixel(onePixelScene(R"({"diffuse": 0, "reflect": [0.5, 1, 1]})", ""));
  expectRgb(c, Rgb{0.5f, 1, 1} * Rgb{0.2f, 0.3f, 0.5f});
}

TEST(Whitted, TransparencyComposesFarToNear) {
  // Front face: (1−τ)·A, then the back face seen from inside: (1−τ)·A, then the background:
  // C = (1−τ)A + τ((1−τ)A + τB).
  RayCounts counts;
  const Rgb c =
      pixel(onePixelScene(R"({"diffuse": [0.2, 0.2, 0.6], "transparency": 0.5})", ""), &counts);
  const Rgb A = Rgb{0.2f, 0.2f, 0.6f} * Rgb{0.1f, 0.2f, 0.3f}, B{0.2f, 0.3f, 0.5f};
  expectRgb(c, 0.5f * A + 0.5f * (0.5f * A + 0.5f * B));
  EXPECT_EQ(counts.transparency, 2u);
}

TEST(Whitted, RefractionThroughTheCentreIsUnbent) {
  // Normal incidence: straight through both interfaces, each weighted k_t.
  RayCounts counts;
  const Rgb c = pixel(onePixelScene(R"({"diffuse": 0, "transmit": 0.9, "ior": 1.5})", ""), &counts);
  expectRgb(c, 0.81f * Rgb{0.2f, 0.3f, 0.5f});
  EXPECT_EQ(counts.refraction, 2u);
}

TEST(Whitted, MaxDepthZeroTracesOnlyTheCameraRay) {
  RayCounts counts;
  const Rgb c = pixel(
      onePixelScene(R"({"diffuse": 0, "reflect": 1})", "", "", R"(, "render": {"max_depth": 0})"),
      &counts);
  EXPECT_EQ(c, Rgb{0.0f});
  EXPECT_EQ(counts.reflection, 0u);
  EXPECT_EQ(counts.camera, 1u);
}

TEST(Whitted, LightBranchesBelowTheWeightCutoffAreNotTraced) {
  RayCounts counts;
  pixel(onePixelScene(R"({"diffuse": 0.5, "reflect": 0.01})", "", "",
                      R"(, "render": {"min_weight": 0.05})"),
        &counts);
  EXPECT_EQ(counts.reflection, 0u);
  pixel(onePixelScene(R"({"diffuse": 0.5, "reflect": 0.1})", "", "",
                      R"(, "render": {"min_weight": 0.05})"),
        &counts);
  EXPECT_EQ(counts.reflection, 1u);
}

TEST(Whitted, TotalInternalReflectionTurnsBack) {
  // A ray inside a glass slab at 60° from the normal (critical angle 41.8°) cannot leave.
  // Set up as a camera inside the slab looking at its top face; the reflected ray then sees
  // the bottom face's far side: with no lights and no ambient everything there is black except
  // the background, which is only reachable by refraction. So TIR ⇒ black, refraction ⇒ bright.
  const std::string scene = [](float degrees) {
    const float a = degrees * float(M_PI) / 180;
    return fmt::format(R"({{
      "camera": {{"eye": [0, 0, 0], "view": [{}, {}, 0], "up": [0, 0, 1], "fov": 0.1}},
      "image": {{"width": 1, "height": 1}}, "background": 1,
      "objects": [
        {{"type": "plane", "point": [0, 1, 0], "normal": [0, 1, 0], "material": {{"diffuse": 0, "transmit": 1, "ior": 1.5}}}},
        {{"type": "plane", "point": [0, -1, 0], "normal": [0, -1, 0], "material": {{"diffuse": 0}}}}
      ]}})",
                       std::sin(a), std::cos(a));
  }(60);
  RayCounts counts;
  const Rgb c = pixel(scene, &counts);
  EXPECT_EQ(c, Rgb{0.0f});
  EXPECT_EQ(counts.reflection, 1u);
  EXPECT_EQ(counts.refraction, 0u);
}

// An emissive sphere is an area light: straight below a sphere of radius R and radiance L_e
// whose centre is d above it, a plane of diffuse k_d gets k_d·∫L_e cos dω = k_d·π·L_e·(R/d)²
// (the lecture's k_d·I·cos, with the light's I spread over its surface).
TEST(SoftShadows, SphericalAreaLightGivesTheAnalyticIrradiance) {
  const Scene scene = test::sceneFromJson(R"({
    "camera": {"eye": [0, 1, 0], "view": [0, -1, 0], "up": [0, 0, 1], "fov": 0.5},
    "image": {"width": 8, "height": 8, "spp": 256},
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": {"diffuse": 0.5}},
                {"type": "sphere", "center": [0, 2, 0], "radius": 0.5,
                 "material": {"diffuse": 0, "emission": 4}}]})");
  double sum = 0;
  const Image img = test::renderWhitted(scene).image;
  for (const Rgb& p : img.pixels) sum += p.r;
  const double expected = 0.5 * std::numbers::pi * 4 * 0.0625;
  EXPECT_NEAR(sum / double(img.pixels.size()), expected, 0.02 * expected);
}

// The furnace for the distributed integrator: inside a closed sphere whose wall emits L_e
// (inwards) and reflects with k_d = a, every point sees the wall's own emission plus one
// diffuse bounce of the area light that is all the rest of the wall — the lecture's k_d (N·L)
// integrated over the hemisphere of radiance L_e, π·a·L_e. (The Whitted integrator follows
// no further diffuse bounces.)
TEST(SoftShadows, FurnaceGivesEmissionPlusOneDiffuseBounce) {
  for (float a : {0.0f, 0.3f, 0.8f}) {
    const Scene scene = test::sceneFromJson(fmt::format(R"({{
      "camera": {{"eye": [0.1, -0.2, 0.05], "view": [0, 0, 1], "fov": 90}},
      "image": {{"width": 8, "height": 8, "spp": 64}},
      "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1,
                    "material": {{"diffuse": {0}, "emission": 0.5, "emission_sides": "back"}}}}]}})",
                                                        a));
    double sum = 0;
    const Image img = test::renderWhitted(scene).image;
    for (const Rgb& p : img.pixels) sum += p.r;
    const double expected = 0.5 * (1 + std::numbers::pi * a);
    EXPECT_NEAR(sum / double(img.pixels.size()), expected, 0.01 * expected) << "albedo " << a;
  }
}

// A ball between a light and the floor, seen from above. A point light casts a hard shadow:
// only pixels on its outline are partly dark. A quad light of the same place casts an umbra
// and a penumbra several pixels wide: many more pixels lie between dark and lit.
TEST(SoftShadows, AnAreaLightCastsAPenumbra) {
  auto partlyShadowed = [](const std::string& light, const std::string& lights) {
    auto render = [&](const std::string& ball) {
      return test::renderWhitted(test::sceneFromJson(R"({
        "camera": {"eye": [0, 2.5, 0.01], "look_at": [0, 0, 0], "fov": 80},
        "image": {"width": 48, "height": 48, "spp": 64},
        "lights": [)" + lights + R"(],
        "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": {"diffuse": 1}})" +
                                                     ball + light + "]}"))
          .image;
    };
    const Image shadowed = render(
        R"(, {"type": "sphere", "center": [0, 1.2, 0], "radius": 0.5, "material": {"diffuse": 0}})");
    const Image unshadowed = render("");
    int partial = 0;  // darker than the floor without the ball, but not black
    for (size_t i = 0; i < shadowed.pixels.size(); ++i) {
      const float v = shadowed.pixels[i].r, lit = unshadowed.pixels[i].r;
      partial += v > 0.05f * lit && v < 0.9f * lit;
    }
    return partial;
  };
  const std::string lamp = R"({"diffuse": 0, "emission": 1})";  // lit downwards
  const int area = partlyShadowed(
      R"(, {"type": "triangle", "vertices": [[-1, 3, -1], [1, 3, -1], [1, 3, 1]], "material": )" +
          lamp +
          R"(}, {"type": "triangle", "vertices": [[-1, 3, -1], [1, 3, 1], [-1, 3, 1]], "material": )" +
          lamp + "}",
      "");
  const int point =
      partlyShadowed("", R"({"type": "point", "position": [0, 3, 0], "intensity": 1})");
  EXPECT_GT(area, 3 * point) << area << " vs " << point;
}

// A spot light: full intensity within the inner angle, none past the outer, smooth between.
TEST(SpotLight, ConeWithASmoothEdge) {
  const SpotLight spot({0, 2, 0}, {0, -1, 0}, Rgb{3.0f}, {1, 0, 0}, 20, 30);
  auto at = [&](float degrees) {  // a point on the floor seen at this angle off the axis
    return spot.sample({2 * std::tan(degrees * std::numbers::pi_v<float> / 180), 0, 0}).intensity.r;
  };
  EXPECT_EQ(at(0), 3);
  EXPECT_EQ(at(19), 3);
  EXPECT_GT(at(25), 0.1f);
  EXPECT_LT(at(25), 2.9f);
  EXPECT_GT(at(22), at(28));
  EXPECT_EQ(at(31), 0);
  const LightSample s = spot.sample({0, 0, 0});
  EXPECT_EQ(s.position, Vec3(0, 2, 0));
  EXPECT_FALSE(s.atInfinity);
  // In a scene: the floor right below is lit like under a point light, far out it is dark.
  const Scene scene = test::sceneFromJson(R"({
    "camera": {"eye": [0, 5, 0.001], "look_at": [0, 0, 0], "fov": 90}, "image": {"width": 9, "height": 9},
    "lights": [{"type": "spot", "position": [0, 2, 0], "direction": [0, -1, 0], "intensity": 1, "angle": 20}],
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": {"diffuse": 1}}]})");
  const Image img = test::renderWhitted(scene).image;
  EXPECT_NEAR(img.at(4, 4).r, 1, 1e-3f);
  EXPECT_EQ(img.at(0, 0).r, 0);
}

}  // namespace
}  // namespace kousen
