#include <gtest/gtest.h>

#include "kousen/image/image_io.h"
#include "kousen/material/texture.h"
#include "kousen/util/error.h"
#include "test_util.h"

namespace kousen {
namespace {

TEST(Texture, CheckerAlternatesBySquaresOfOneOverScale) {
  const CheckerTexture c(Rgb{1.0f}, Rgb{0.0f}, 8);
  EXPECT_EQ(c.evaluate({0.01f, 0.01f}), Rgb(1.0f));
  EXPECT_EQ(c.evaluate({0.13f, 0.01f}), Rgb(0.0f));
  EXPECT_EQ(c.evaluate({0.13f, 0.13f}), Rgb(1.0f));
  EXPECT_EQ(c.evaluate({-0.01f, 0.01f}), Rgb(0.0f));  // the pattern continues below 0
}

TEST(Texture, ImageIsBilinearBetweenTexelCentresAndRepeats) {
  Image img(2, 2);  // row 0 is the top: red green / blue white
  img.at(0, 0) = {1, 0, 0};
  img.at(1, 0) = {0, 1, 0};
  img.at(0, 1) = {0, 0, 1};
  img.at(1, 1) = {1, 1, 1};
  const ImageTexture t(img);
  EXPECT_EQ(t.evaluate({0.25f, 0.25f}), Rgb(0, 0, 1));  // v = 0 is the bottom row
  EXPECT_EQ(t.evaluate({0.75f, 0.75f}), Rgb(0, 1, 0));
  EXPECT_EQ(t.evaluate({0.5f, 0.5f}), Rgb(0.5f, 0.5f, 0.5f));          // the four averaged
  EXPECT_EQ(t.evaluate({0.5f, 0.25f}), Rgb(0.5f, 0.5f, 1));            // between blue and white
  EXPECT_EQ(t.evaluate({1.25f, -0.75f}), t.evaluate({0.25f, 0.25f}));  // repeated
  EXPECT_EQ(t.evaluate({0.0f, 0.25f}), Rgb(0.5f, 0.5f, 1));  // the edge blends with the far side
}

// A checkered plane lit head-on, no ambient: each pixel is k_d(uv)·I exactly.
TEST(Texture, CheckeredPlaneRendersItsSquares) {
  const Scene scene = test::sceneFromJson(R"({
    "camera": {"eye": [0, 0, 5], "view": [0, 0, -1], "fov": 20},
    "image": {"width": 16, "height": 16},
    "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 1}],
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1],
                 "material": {"texture": {"type": "checker", "scale": 2, "colours": [[0.9, 0.1, 0.1], [0.1, 0.1, 0.9]]}}}]})");
  int red = 0, blue = 0;
  for (const Rgb& p : test::renderWhitted(scene).image.pixels) {
    red += p == Rgb(0.9f, 0.1f, 0.1f);
    blue += p == Rgb(0.1f, 0.1f, 0.9f);
  }
  EXPECT_EQ(red + blue, 256);
  EXPECT_GT(red, 32);
  EXPECT_GT(blue, 32);
}

TEST(Texture, ImageTextureFromAFileAndItsErrors) {
  Image img(4, 2);
  for (Rgb& p : img.pixels) p = {0.25f, 0.5f, 0.75f};
  const auto path = std::filesystem::temp_directory_path() / "kousen-texture.pfm";
  writeImage(img, path);
  const Scene scene = test::sceneFromJson(R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
    "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1,
                 "material": {"texture": {"type": "image", "file": ")" +
                                          path.string() + R"("}}}]})");
  EXPECT_EQ(scene.materials.back()->diffuseAt({0.3f, 0.6f}), Rgb(0.25f, 0.5f, 0.75f));
  try {
    test::sceneFromJson(R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
      "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1,
                   "material": {"texture": {"type": "image", "file": "no-such.png"}}}]})");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("objects[0].material.texture.file"), std::string::npos) << m;
    EXPECT_NE(m.find("no-such.png"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace kousen
