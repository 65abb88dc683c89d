// Mitsuba 3 import: its conventions (right-handed look_at, fov axes, transforms in document
// order, max_depth counting the camera ray, named indices and metals, plastic as a coat),
// forward references and includes, $-parameters, errors with file and line; the real scenes
// under ../shared/data (skipped when absent).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "kousen/image/image_io.h"
#include "kousen/render/path.h"
#include "kousen/scene/error.h"
#include "kousen/scene/mitsuba_import.h"
#include "kousen/scene/scene_loader.h"
#include "test_util.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kScratch = "MitsubaImport";
fs::path scratchDir() { return test::tempDir(kScratch); }

json importXml(const std::string& body, std::vector<std::string>* warnings = nullptr,
               const std::string& name = "scene.xml") {
  return importMitsuba(
      test::writeTemp(kScratch, name, "<scene version=\"3.0.0\">\n" + body + "\n</scene>\n"),
      warnings);
}

Vec3 vec(const json& j) { return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()}; }

const char* kCamera = R"(<sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="8"/></film>
    <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
  </sensor>)";

TEST(MitsubaImport, LookAtIsRightHandedAndTheImageShowsWhatMitsubaShows) {
  // Mitsuba renders right-handed: from +z looking at the origin, +x is on the image's right.
  const json scene = importXml(std::string(kCamera) + R"(
    <integrator type="path"><integer name="max_depth" value="2"/></integrator>
    <shape type="sphere"><point name="center" x="1" y="0" z="0"/><float name="radius" value="0.6"/>
      <emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>)");
  const json& screen = scene["camera"]["screen"];
  EXPECT_LT(screen["left"].get<double>(), screen["right"].get<double>());  // not mirrored
  // fov along x (the default axis): right = tan(20°), top = right / aspect.
  EXPECT_NEAR(screen["right"].get<double>(), std::tan(20 * std::numbers::pi / 180), 1e-6);
  EXPECT_NEAR(screen["top"].get<double>(), std::tan(20 * std::numbers::pi / 180) / 2, 1e-6);
  const Scene s = loadSceneFromJson(scene, "imported", fs::temp_directory_path(), nullptr);
  const Image img = test::renderWith(s, PathIntegrator(s)).image;
  float left = 0, right = 0;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) (x < 8 ? left : right) += img.at(x, y).x;
  EXPECT_GT(right, 10 * left + 1);
}

TEST(MitsubaImport, TransformsApplyInDocumentOrderAndDepthCountsTheCameraRay) {
  const json scene = importXml(R"(
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <shape type="sphere"><transform name="to_world"><translate x="1"/><scale value="2"/></transform></shape>)");
  EXPECT_NEAR(vec(scene["objects"][0]["center"]).x, 2, 1e-6f);  // translated, then scaled
  EXPECT_NEAR(scene["objects"][0]["radius"].get<float>(), 2, 1e-6f);
  EXPECT_EQ(scene["render"]["max_depth"], 2);
  EXPECT_EQ(importXml(R"(<integrator type="direct"/>)")["render"]["max_depth"], 1);
  EXPECT_EQ(importXml(R"(<integrator type="path"/>)")["render"]["max_depth"], 100);
}

TEST(MitsubaImport, MatricesAreRowMajorAndEnvmapsLookAlongMinusZAtTheirLeftEdge) {
  const json scene = importXml(R"(
    <shape type="sphere"><transform name="to_world">
      <matrix value="1 0 0 3  0 1 0 4  0 0 1 5  0 0 0 1"/></transform></shape>)");
  EXPECT_EQ(vec(scene["objects"][0]["center"]), Vec3(3, 4, 5));
  // An 8 × 4 map bright only in its first column: Mitsuba looks that way along −z.
  Image map(8, 4);
  for (int y = 0; y < 4; ++y) map.at(0, y) = Rgb{1.0f};
  writeImage(map, scratchDir() / "sky.pfm");
  const json withSky =
      importXml(R"(<emitter type="envmap"><string name="filename" value="sky.pfm"/></emitter>)");
  const Scene s = loadSceneFromJson(withSky, "imported", scratchDir(), nullptr);
  ASSERT_TRUE(s.environment);
  EXPECT_GT(s.environment->radiance({0, 0, -1}).x, 0.4f);
  EXPECT_LT(s.environment->radiance({0, 0, 1}).x, 1e-6f);
}

TEST(MitsubaImport, BsdfsMapToKousensMaterials) {
  std::vector<std::string> warnings;
  const json scene = importXml(R"(
    <shape type="sphere"><bsdf type="roughconductor"><string name="material" value="Au"/>
      <float name="alpha" value="0.2"/></bsdf></shape>
    <shape type="sphere"><bsdf type="dielectric"><string name="int_ior" value="bk7"/>
      <string name="ext_ior" value="air"/></bsdf></shape>
    <shape type="sphere"><bsdf type="twosided"><bsdf type="roughplastic">
      <rgb name="diffuse_reflectance" value="0.1, 0.2, 0.3"/><float name="alpha" value="0.3"/>
      <string name="distribution" value="ggx"/></bsdf></bsdf></shape>
    <shape type="sphere"><bsdf type="hair"/></shape>)",
                               &warnings);
  const json& o = scene["objects"];
  EXPECT_NEAR(vec(o[0]["material"]["eta"]).x, 0.143f, 1e-6f);
  EXPECT_NEAR(o[0]["material"]["roughness"].get<float>(), 0.2f, 1e-6f);
  EXPECT_NEAR(o[1]["material"]["ior"].get<float>(), 1.5046f / 1.000277f, 1e-5f);
  EXPECT_NEAR(o[2]["material"]["coat"]["roughness"].get<float>(), 0.3f, 1e-6f);
  EXPECT_NEAR(vec(o[2]["material"]["diffuse"]).z, 0.3f, 1e-6f);
  EXPECT_EQ(o[3]["material"]["diffuse"], 0.5);
  bool beckmann = false, hair = false;
  for (const std::string& w : warnings) {
    beckmann |= w.find("Beckmann") != std::string::npos;  // the first shape's default
    hair |= w.find("'hair'") != std::string::npos && w.find("scene.xml:") != std::string::npos;
  }
  EXPECT_TRUE(beckmann);
  EXPECT_TRUE(hair);
}

TEST(MitsubaImport, ReferencesMayPointForwardAndIntoIncludes) {
  test::writeTemp(kScratch, "part.xml", R"(<scene version="3.0.0">
    <shape type="rectangle"><ref id="later"/><ref id="light"/></shape></scene>)");
  const json scene = importXml(R"(<default name="r" value="0.25"/>
    <include filename="part.xml"/>
    <bsdf type="diffuse" id="later"><rgb name="reflectance" value="$r"/></bsdf>
    <emitter type="area" id="light"><rgb name="radiance" value="3"/></emitter>)");
  const json& m = scene["objects"][0]["material"];
  EXPECT_NEAR(vec(m["diffuse"]).x, 0.25f, 1e-6f);
  EXPECT_NEAR(vec(m["emission"]).y, 3, 1e-6f);
  EXPECT_EQ(scene["objects"][0]["indices"].size(), 6u);
}

TEST(MitsubaImport, ErrorsNameTheFileAndLine) {
  auto message = [](const std::string& body) {
    try {
      importXml(body);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(
      message("\n<shape type=\"obj\"><string name=\"filename\" value=\"missing.obj\"/></shape>")
          .find("scene.xml:3: <shape>: cannot find the file 'missing.obj'"),
      std::string::npos);
  EXPECT_NE(
      message("<shape type=\"sphere\"><ref id=\"nope\"/></shape>").find("no BSDF or area emitter"),
      std::string::npos);
  EXPECT_NE(
      message("<integrator type=\"path\"><integer name=\"max_depth\" value=\"$d\"/></integrator>")
          .find("no value for $d"),
      std::string::npos);
  EXPECT_NE(message("<shape type=\"sphere\">").find("XML error"), std::string::npos);
}

// Every Mitsuba scene of the shared data (fragments are read through the scenes that include
// them), tiny: it imports, loads and renders, finite and lit.
TEST(MitsubaImport, SharedScenesRender) {
  const fs::path root = KOUSEN_SHARED_DIR "/data";
  if (!fs::is_directory(root)) GTEST_SKIP() << "no " << root << " (../shared/data is absent)";
  int rendered = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".xml" || entry.path().parent_path().filename() == "fragments")
      continue;
    SCOPED_TRACE(entry.path().string());
    test::expectRendersLit(importMitsuba(entry.path(), nullptr), entry.path());
    ++rendered;
  }
  EXPECT_GE(rendered, 5);
}

}  // namespace
}  // namespace kousen
