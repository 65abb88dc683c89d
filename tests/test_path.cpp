// The path tracer against analytic radiance: the furnace, a point light's and a spherical area
// light's irradiance on a Lambertian (and a coated) plane, and the three direct-light strategies
// agreeing, for diffuse and for every rough lobe.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kousen/render/path.h"
#include "test_util.h"

namespace kousen {
namespace {

using Strategy = PathIntegrator::Strategy;

RenderResult renderPath(const Scene& scene, Strategy strategy = Strategy::kMis, int threads = 1) {
  return test::renderWith(scene, PathIntegrator(scene, strategy), threads);
}

Rgb mean(const Image& image) {
  Rgb sum{0.0f};
  for (const Rgb& p : image.pixels) sum += p;
  return sum / float(image.pixels.size());
}

// Inside a closed sphere whose wall emits Le and reflects diffusely with albedo a, every
// direction sees Le + a·Le + a²·Le + … = Le / (1 − a).
TEST(PathTracer, FurnaceRadianceIsLeOverOneMinusAlbedo) {
  for (float a : {0.0f, 0.5f, 0.8f}) {
    const Scene scene = test::sceneFromJson(fmt::format(R"({{
      "camera": {{"eye": [0.1, -0.2, 0.05], "view": [0, 0, 1], "fov": 90}},
      "image": {{"width": 8, "height": 8, "spp": 64}},
      "render": {{"integrator": "path", "max_depth": 1000}},
      "objects": [{{"type": "sphere", "center": [0, 0, 0], "radius": 1,
                    "material": {{"diffuse": {0}, "emission": 0.5, "emission_sides": "back"}}}}]}})",
                                                        a));
    const RenderResult r = renderPath(scene);
    const float expected = 0.5f / (1 - a);
    EXPECT_NEAR(mean(r.image).r, expected, 0.02f * expected) << "albedo " << a;
    EXPECT_EQ(r.rays.nonFiniteSamples, 0u);
  }
}

// A point light of intensity I at height h over a Lambertian plane of albedo a: straight
// below it the plane's radiance is a/π · I/h². Nothing else lights the plane: exact.
TEST(PathTracer, PointLightOnALambertianPlane) {
  const Scene scene = test::sceneFromJson(R"({
    "camera": {"eye": [0, 1, 0], "view": [0, -1, 0], "up": [0, 0, 1], "fov": 0.5},
    "image": {"width": 4, "height": 4, "spp": 4},
    "render": {"integrator": "path"},
    "lights": [{"type": "point", "position": [0, 2, 0], "intensity": 3, "attenuation": [0, 0, 1]}],
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0],
                 "material": {"diffuse": 0.5}}]})");
  const float expected = 0.5f * std::numbers::inv_pi_v<float> * 3 / 4;
  for (const Rgb& p : renderPath(scene).image.pixels) EXPECT_NEAR(p.r, expected, 1e-3f * expected);
}

// A sphere of radius R and radiance Le whose centre is d above the plane gives irradiance
// π·Le·(R/d)² straight below it, so radiance a·Le·(R/d)². Light sampling alone, BSDF sampling
// alone and their MIS combination must all converge to it.
TEST(PathTracer, SphericalAreaLightAllStrategiesAgreeWithTheAnalyticValue) {
  const Scene scene = test::sceneFromJson(R"({
    "camera": {"eye": [0, 1, 0], "view": [0, -1, 0], "up": [0, 0, 1], "fov": 0.5},
    "image": {"width": 8, "height": 8, "spp": 1024},
    "render": {"integrator": "path", "max_depth": 1},
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": {"diffuse": 0.5}},
                {"type": "sphere", "center": [0, 2, 0], "radius": 0.5,
                 "material": {"diffuse": 0, "emission": 4}}]})");
  // (A sphere's front is its outside, the side facing the plane.)
  const float expected = 0.5f * 4 * 0.25f / 4;
  for (Strategy s : {Strategy::kMis, Strategy::kLightOnly, Strategy::kBsdfOnly}) {
    const Rgb m = mean(renderPath(scene, s).image);
    EXPECT_NEAR(m.r, expected, 0.04f * expected) << "strategy " << int(s);
  }
  EXPECT_EQ(PathIntegrator(scene).emitterCount(), 1u);
}

// A quad light (two triangles, emitting downwards) over the plane: light sampling by area on
// triangles, BSDF sampling and MIS must agree (no closed form needed for that).
TEST(PathTracer, TriangleLightStrategiesAgree) {
  const Scene scene = test::sceneFromJson(R"({
    "camera": {"eye": [0, 1, 0], "view": [0, -1, 0], "up": [0, 0, 1], "fov": 0.5},
    "image": {"width": 8, "height": 8, "spp": 1024},
    "render": {"integrator": "path", "max_depth": 1},
    "materials": {"light": {"diffuse": 0, "emission": 2}},
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": {"diffuse": 0.5}},
                {"type": "triangle", "vertices": [[-1, 2, -1], [1, 2, -1], [1, 2, 1]], "material": "light"},
                {"type": "triangle", "vertices": [[-1, 2, -1], [1, 2, 1], [-1, 2, 1]], "material": "light"}]})");
  EXPECT_EQ(PathIntegrator(scene).emitterCount(), 2u);
  const float mis = mean(renderPath(scene, Strategy::kMis).image).r;
  // The quad subtends a solid angle whose cosine-weighted share is ~0.2 of the hemisphere.
  EXPECT_GT(mis, 0.05f);
  for (Strategy s : {Strategy::kLightOnly, Strategy::kBsdfOnly})
    EXPECT_NEAR(mean(renderPath(scene, s).image).r, mis, 0.04f * mis) << "strategy " << int(s);
}

// The same quad light seen in rough reflection and refraction: a rough mirror, a rough gold
// conductor, a coated (plastic) plane and rough glass. The light's glossy image is found by
// light sampling and by the microfacet sampling alike (GGX and Beckmann), so the three
// strategies agree only if every lobe's f, pdf and sample are consistent.
TEST(PathTracer, RoughLobesStrategiesAgree) {
  // (Rough glass is seen from below: the light refracted through it, leaving the glass.)
  const std::pair<const char*, float> cases[] = {
      {R"({"diffuse": 0, "reflect": 1, "roughness": 0.3})", 1},
      {R"({"diffuse": 0, "eta": [0.2, 0.92, 1.1], "k": [3.9, 2.45, 2.14], "roughness": 0.1})", 1},
      {R"({"diffuse": 0.5, "coat": {"ior": 1.5, "roughness": 0.2}})", 1},
      {R"({"diffuse": 0, "transmit": 1, "ior": 1.5, "roughness": 0.4})", -1},
      {R"({"diffuse": 0, "reflect": 1, "roughness": 0.3, "distribution": "beckmann"})", 1},
      {R"({"diffuse": 0, "eta": [0.2, 0.92, 1.1], "k": [3.9, 2.45, 2.14], "roughness": 0.1, "distribution": "beckmann"})",
       1},
      {R"({"diffuse": 0.5, "coat": {"ior": 1.5, "roughness": 0.2}, "distribution": "beckmann"})",
       1},
      {R"({"diffuse": 0, "transmit": 1, "ior": 1.5, "roughness": 0.4, "distribution": "beckmann"})",
       -1}};
  for (const auto& [material, eyeY] : cases) {
    const Scene scene = test::sceneFromJson(fmt::format(R"({{
      "camera": {{"eye": [0, {1}, 0.3], "look_at": [0, 0, 0], "up": [0, 0, 1], "fov": 30}},
      "image": {{"width": 8, "height": 8, "spp": 1024}},
      "render": {{"integrator": "path", "max_depth": 1}},
      "materials": {{"light": {{"diffuse": 0, "emission": 2}}}},
      "objects": [{{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": {0}}},
                  {{"type": "triangle", "vertices": [[-1, 2, -1], [1, 2, -1], [1, 2, 1]], "material": "light"}},
                  {{"type": "triangle", "vertices": [[-1, 2, -1], [1, 2, 1], [-1, 2, 1]], "material": "light"}}]}})",
                                                        material, eyeY));
    const float mis = mean(renderPath(scene, Strategy::kMis).image).r;
    EXPECT_GT(mis, 0.05f) << material;
    for (Strategy s : {Strategy::kLightOnly, Strategy::kBsdfOnly})
      EXPECT_NEAR(mean(renderPath(scene, s).image).r, mis, 0.04f * mis)
          << material << ", strategy " << int(s);
  }
}

// A coated Lambertian plane straight under a point light, seen from straight above: the light
// enters and leaves the coat at normal incidence, so the radiance is a/π·(1 − F0)²·I/h² with
// F0 = ((η − 1)/(η + 1))²; the smooth coat's own mirror image of a point light is invisible.
TEST(PathTracer, PointLightOnACoatedPlane) {
  const Scene scene = test::sceneFromJson(R"({
    "camera": {"eye": [0, 1, 0], "view": [0, -1, 0], "up": [0, 0, 1], "fov": 0.5},
    "image": {"width": 4, "height": 4, "spp": 4},
    "render": {"integrator": "path", "max_depth": 1},
    "lights": [{"type": "point", "position": [0, 2, 0], "intensity": 3, "attenuation": [0, 0, 1]}],
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0],
                 "material": {"diffuse": 0.5, "coat": {"ior": 1.5}}}]})");
  const float f0 = 0.04f;
  const float expected = 0.5f * std::numbers::inv_pi_v<float> * (1 - f0) * (1 - f0) * 3 / 4;
  for (const Rgb& p : renderPath(scene).image.pixels) EXPECT_NEAR(p.r, expected, 2e-3f * expected);
}

// Tiny very bright lights and grazing angles: noisy, but never NaN or infinite.
TEST(PathTracer, NoNonFiniteSamplesOnAHardScene) {
  const Scene scene = test::sceneFromJson(R"({
    "camera": {"eye": [0, 0.01, 5], "look_at": [0, 0, -5], "fov": 40},
    "image": {"width": 16, "height": 16, "spp": 8},
    "render": {"integrator": "path", "max_depth": 50},
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": {"diffuse": 0.9, "reflect": 0.05}},
                {"type": "sphere", "center": [0, 0.0002, 0], "radius": 0.0001, "material": {"emission": 1e12}},
                {"type": "sphere", "center": [1, 1, -2], "radius": 1, "material": {"diffuse": 0, "transmit": 1, "ior": 1.5}},
                {"type": "sphere", "center": [-1, 0.5, -1], "radius": 0.5, "material": {"diffuse": 0, "transmit": 1, "ior": 1.5, "roughness": 0.001}},
                {"type": "sphere", "center": [2, 0.5, -1], "radius": 0.5, "material": {"diffuse": 0, "reflect": 1, "roughness": 0.001}},
                {"type": "sphere", "center": [-2, 0.5, -1], "radius": 0.5, "material": {"diffuse": 0.5, "coat": {"roughness": 0.001}}},
                {"type": "triangle", "vertices": [[-3, 0, -3], [3, 0, -3], [0, 1e-7, -3.0000001]], "material": {"emission": 5, "emission_sides": "both"}}]})");
  const RenderResult r = renderPath(scene);
  EXPECT_EQ(r.rays.nonFiniteSamples, 0u);
  for (const Rgb& p : r.image.pixels) EXPECT_TRUE(isFinite(p));
}

TEST(PathTracer, SameImageBitForBitOnOneAndTwoThreads) {
  const Scene scene = test::sceneFromJson(R"({
    "camera": {"eye": [0, 1, 4], "look_at": [0, 0.5, 0]},
    "image": {"width": 24, "height": 16, "spp": 4},
    "render": {"integrator": "path"},
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": {"diffuse": 0.7}},
                {"type": "sphere", "center": [0, 0.5, 0], "radius": 0.5, "material": {"diffuse": 0.2, "reflect": 0.6}},
                {"type": "sphere", "center": [1, 2, 1], "radius": 0.3, "material": {"emission": 10}}]})");
  const Image one = renderPath(scene, Strategy::kMis, 1).image;
  const Image two = renderPath(scene, Strategy::kMis, 2).image;
  EXPECT_TRUE(one.pixels == two.pixels);
}

}  // namespace
}  // namespace kousen
