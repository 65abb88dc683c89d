// Spawned rays must not re-hit their own surface (shadow acne) nor pass through thin walls,
// whatever the scene's scale: the same scene scaled by 1e-3 and 1e4 must render as at scale 1.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "kousen/render/aov.h"
#include "test_util.h"

namespace kousen {
namespace {

std::string scaledScene(double s) {
  // Spheres on a triangle floor, a glass ball, a mirror, and a thin wall (0.001 thick) between
  // the key light and the back half of the floor. No falloff, so the light does not scale.
  return fmt::format(R"({{
    "camera": {{"eye": [{0}, {1}, {2}], "look_at": [0, {3}, 0], "fov": 45}},
    "image": {{"width": 64, "height": 48}},
    "ambient": 0.1, "background": [0.1, 0.1, 0.2],
    "render": {{"max_depth": 6}},
    "lights": [{{"type": "point", "position": [{4}, {5}, {6}], "intensity": 0.8}},
               {{"type": "directional", "direction": [-1, -2, -1], "intensity": 0.3}}],
    "objects": [
      {{"type": "sphere", "center": [{7}, {8}, 0], "radius": {8}, "material": {{"diffuse": [0.8, 0.3, 0.2], "specular": 0.4, "shininess": 40}}}},
      {{"type": "sphere", "center": [{9}, {10}, {11}], "radius": {10}, "material": {{"diffuse": 0, "transmit": 0.9, "reflect": 0.1, "ior": 1.5}}}},
      {{"type": "sphere", "center": [0, {10}, {12}], "radius": {10}, "material": {{"diffuse": 0.1, "reflect": 0.8}}}},
      {{"type": "triangle", "vertices": [[{13}, 0, {13}], [{14}, 0, {13}], [{13}, 0, {14}]], "material": {{"diffuse": 0.7}}}},
      {{"type": "triangle", "vertices": [[{14}, 0, {14}], [{13}, 0, {14}], [{14}, 0, {13}]], "material": {{"diffuse": 0.7}}}},
      {{"type": "triangle", "vertices": [[{15}, 0, {16}], [{15}, {17}, {16}], [{15}, 0, {18}]], "material": {{"diffuse": 0.5}}}},
      {{"type": "triangle", "vertices": [[{19}, 0, {16}], [{19}, {17}, {16}], [{19}, 0, {18}]], "material": {{"diffuse": 0.5}}}}
    ]}})",
                     0.5 * s, 2.5 * s, 6 * s, 0.5 * s, 4 * s, 6 * s, 3 * s, -1 * s, 0.8 * s,
                     1.2 * s, 0.6 * s, 1.5 * s, -1.5 * s, -10 * s, 10 * s, 1.8 * s, -10 * s, 3 * s,
                     10 * s, 1.801 * s);
}

// Fraction of pixels that differ by more than `tol` in some channel.
double differingFraction(const Image& a, const Image& b, float tol) {
  size_t differ = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i)
    differ += maxComponent(abs(a.pixels[i] - b.pixels[i])) > tol;
  return double(differ) / double(a.pixels.size());
}

class ScaleInvariance : public ::testing::TestWithParam<double> {};

TEST_P(ScaleInvariance, ScaledSceneRendersLikeTheOriginal) {
  const Image reference = test::renderWhitted(test::sceneFromJson(scaledScene(1))).image;
  const Image scaled = test::renderWhitted(test::sceneFromJson(scaledScene(GetParam()))).image;
  // Acne or leaks would change whole regions; float rounding moves at most a few edge pixels.
  EXPECT_LT(differingFraction(reference, scaled, 0.02f), 0.005) << "scale " << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Scales, ScaleInvariance, ::testing::Values(1e-3, 1e4));

TEST(SelfIntersection, NoAcneOnALitSphereAtAnyScale) {
  // A sphere lit head-on by a directional light, nothing else in the scene: every visible
  // point must get exactly k_d·(N·L). A self-shadowed sample would drop to black.
  for (double s : {1e-3, 1.0, 1e4}) {
    const Scene scene = test::sceneFromJson(fmt::format(R"({{
      "camera": {{"eye": [0, 0, {0}], "view": [0, 0, -1], "fov": 30}},
      "image": {{"width": 64, "height": 64}}, "background": [0, 0, 7],
      "lights": [{{"type": "directional", "direction": [0, 0, -1], "intensity": 1}}],
      "objects": [{{"type": "sphere", "center": [{1}, {2}, 0], "radius": {3}, "material": {{"diffuse": 1}}}}]
    }})",
                                                        10 * s, 0.1 * s, -0.2 * s, 2 * s));
    const Image colour = test::renderWhitted(scene).image;
    AovIntegrator normals(scene, Aov::kNormal);
    const Image n = render(scene.camera.make(64, 64), normals,
                           {.width = 64, .height = 64, .spp = 1, .seed = 0, .threads = 1})
                        .image;
    int lit = 0;
    for (size_t i = 0; i < colour.pixels.size(); ++i) {
      if (colour.pixels[i] == Rgb(0, 0, 7)) continue;  // background
      ++lit;
      EXPECT_NEAR(colour.pixels[i].r, std::max(0.0f, n.pixels[i].b), 1e-5f)
          << "pixel " << i << " at scale " << s;
    }
    EXPECT_GT(lit, 500);
  }
}

// Three placements of one mesh as instances (one BVH, rays moved to its space) render like
// three copies moved to world space: the same shadows, reflections and no acne.
TEST(Instances, RenderLikeTransformedCopies) {
  const std::string transforms[] = {
      R"([{"scale": [1, 1.5, 1]}, {"translate": [-2.2, 1.5, 0]}])",
      R"([{"rotate": {"axis": [0, 1, 0], "degrees": 30}}, {"translate": [0, 1, -1]}])",
      R"([{"scale": [0.7, 0.7, -0.7]}, {"translate": [2, 0.7, 0.5]}])"};
  std::string instances, copies;
  for (const std::string& t : transforms) {
    instances += R"(, {"type": "instance", "of": "ball", "transform": )" + t + "}";
    copies += R"(, {"type": "mesh", "file": "scenes/models/lowpoly-sphere-smooth.obj",
                    "material": "shiny", "transform": )" +
              t + "}";
  }
  auto scene = [](const std::string& extra, const std::string& objects) {
    return R"({"camera": {"eye": [0, 3, 8], "look_at": [0, 1, 0], "fov": 45},
      "image": {"width": 64, "height": 48}, "ambient": 0.1, "background": [0.1, 0.1, 0.2],
      "materials": {"shiny": {"diffuse": [0.7, 0.4, 0.2], "specular": 0.5, "reflect": 0.3}},
      "lights": [{"type": "point", "position": [3, 6, 4], "intensity": 0.9}],)" +
           extra + R"("objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0],
                                   "material": {"diffuse": 0.6, "reflect": 0.2}})" +
           objects + "]}";
  };
  const Scene a = test::sceneFromJson(scene(
      R"("meshes": {"ball": {"file": "scenes/models/lowpoly-sphere-smooth.obj", "material": "shiny"}},)",
      instances));
  const Scene b = test::sceneFromJson(scene("", copies));
  EXPECT_EQ(a.shapes.size(), 1 + 3 + 1u);  // the mesh once, three instances, the plane
  EXPECT_LT(a.geometryBytesEstimate * 2, b.geometryBytesEstimate);
  const Image ia = test::renderWhitted(a).image, ib = test::renderWhitted(b).image;
  EXPECT_LT(differingFraction(ia, ib, 0.02f), 0.005);
  double sum = 0;  // not trivially equal: the balls are there and lit
  for (const Rgb& p : ia.pixels) sum += p.r;
  EXPECT_GT(sum / double(ia.pixels.size()), 0.15);
}

// An instance scaled by 1e4 far from the origin: its hit points carry the transform's rounding,
// and shadow rays must start past it (a self-shadowed pixel would be black).
TEST(Instances, NoAcneWhenScaledUp) {
  const Scene scene = test::sceneFromJson(R"({
    "camera": {"eye": [3e5, 2e5, 6e4], "look_at": [3e5, 2e5, 0], "fov": 30},
    "image": {"width": 64, "height": 64}, "background": [0, 0, 7],
    "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 1}],
    "meshes": {"ball": {"file": "scenes/models/lowpoly-sphere-flat.obj", "material": {"diffuse": 1}}},
    "objects": [{"type": "instance", "of": "ball",
                 "transform": [{"scale": 1e4}, {"translate": [3e5, 2e5, 0]}]}]})");
  const Image colour = test::renderWhitted(scene).image;
  int lit = 0, black = 0;
  for (const Rgb& p : colour.pixels) {
    if (p == Rgb(0, 0, 7)) continue;
    ++lit;
    black += p == Rgb(0.0f);
  }
  EXPECT_GT(lit, 500);
  EXPECT_LT(black, lit / 50) << black << " of " << lit << " visible pixels are black";
}

}  // namespace
}  // namespace kousen
