// pbrt-v4 import: pbrt's conventions (left-handed LookAt, column-major matrices, fov of the
// shorter side, roughness remapping, named spectra, emitting sides) as Kousen JSON, checked on
// hand-written files and on the real scenes under ../shared/data (skipped when absent).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "kousen/render/path.h"
#include "kousen/scene/json_writer.h"
#include "kousen/scene/pbrt_import.h"
#include "kousen/scene/scene_loader.h"
#include "kousen/util/error.h"
#include "test_util.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kScratch = "PbrtImport";
fs::path scratchDir() { return test::tempDir(kScratch); }

json importText(const std::string& text, std::vector<std::string>* warnings = nullptr,
                const std::string& name = "scene.pbrt") {
  return json(writeSceneJson(importPbrt(test::writeTemp(kScratch, name, text), warnings)));
}

Vec3 vec(const json& j) { return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()}; }

Image render(const json& scene, int threads = 1) {
  const Scene s = loadSceneFromJson(scene, "imported", scratchDir(), nullptr);
  return test::renderWith(s, PathIntegrator(s), threads).image;
}

TEST(PbrtImport, LookAtIsLeftHandedAndTheFovSpansTheShorterSide) {
  const json wide = importText(R"(LookAt 0 0 5  0 0 0  0 1 0
    Camera "perspective" "float fov" [ 45 ]
    Film "rgb" "integer xresolution" [ 40 ] "integer yresolution" [ 20 ]
    WorldBegin)");
  const json& c = wide["camera"];
  const Vec3 eye = vec(c["eye"]), view = vec(c["view"]), up = vec(c["up"]);
  EXPECT_NEAR(eye.z, 5, 1e-5f);
  EXPECT_NEAR(view.z, -1, 1e-5f);
  EXPECT_NEAR(up.y, 1, 1e-5f);
  // pbrt's image right is up × dir = −x here, where Kousen's (view × up) would be +x: the window
  // is mirrored. The fov is the vertical one for a wide image.
  const double t = std::tan(22.5 * std::numbers::pi / 180);
  EXPECT_NEAR(c["screen"]["top"].get<double>(), t, 1e-6);
  EXPECT_NEAR(c["screen"]["left"].get<double>(), 2 * t, 1e-6);
  EXPECT_NEAR(c["screen"]["right"].get<double>(), -2 * t, 1e-6);
  const json tall = importText(R"(LookAt 0 0 5  0 0 0  0 1 0
    Camera "perspective" "float fov" [ 45 ]
    Film "rgb" "integer xresolution" [ 20 ] "integer yresolution" [ 40 ]
    WorldBegin)");
  EXPECT_NEAR(tall["camera"]["screen"]["left"].get<double>(), t, 1e-6);  // horizontal now
  EXPECT_NEAR(tall["camera"]["screen"]["top"].get<double>(), 2 * t, 1e-6);
}

TEST(PbrtImport, TheImageShowsWhatPbrtShows) {
  // Looking down −z from +z with y up, pbrt puts world −x on the image's right: an emitter at
  // x = −1 lights the right half.
  const json scene = importText(R"(LookAt 0 0 5  0 0 0  0 1 0
    Camera "perspective" "float fov" [ 40 ]
    Film "rgb" "integer xresolution" [ 16 ] "integer yresolution" [ 8 ]
    Sampler "sobol" "integer pixelsamples" [ 4 ]
    WorldBegin
    AttributeBegin
      AreaLightSource "diffuse" "rgb L" [ 1 1 1 ]
      Translate -1 0 0
      Shape "sphere" "float radius" [ 0.6 ]
    AttributeEnd)");
  const Image img = render(scene);
  float left = 0, right = 0;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) (x < 8 ? left : right) += img.at(x, y).r;
  EXPECT_GT(right, 10 * left + 1);
}

TEST(PbrtImport, TransformsAreColumnMajorAndComposeLikePbrt) {
  // Transform's 16 numbers are columns: the last four are the translation. Translate then
  // Scale: the object is scaled first, then moved (pbrt post-multiplies the CTM).
  const json a = importText(R"(WorldBegin
    Transform [ 1 0 0 0  0 1 0 0  0 0 1 0  3 4 5 1 ]
    Shape "sphere" "float radius" [ 1 ])");
  EXPECT_EQ(vec(a["objects"][0]["center"]), Vec3(3, 4, 5));
  const json b = importText(R"(WorldBegin
    Translate 1 0 0
    Scale 2 2 2
    Rotate 90 0 0 1
    Shape "sphere" "float radius" [ 0.5 ])");
  EXPECT_NEAR(vec(b["objects"][0]["center"]).x, 1, 1e-6f);
  EXPECT_NEAR(b["objects"][0]["radius"].get<float>(), 1, 1e-6f);
  // A mesh keeps the CTM as its transform (rows of Kousen's matrix).
  const json m = importText(R"(WorldBegin
    Translate 0 2 0
    Shape "trianglemesh" "point3 P" [ 0 0 0  1 0 0  0 1 0 ] "integer indices" [ 0 1 2 ])");
  EXPECT_FLOAT_EQ(m["objects"][0]["transform"][0]["matrix"][1][3].get<float>(), 2);
}

TEST(PbrtImport, MaterialsMapToKousensBsdfs) {
  std::vector<std::string> warnings;
  const json scene = importText(R"(WorldBegin
    MakeNamedMaterial "a" "string type" [ "conductor" ] "spectrum eta" [ "metal-Au-eta" ]
        "spectrum k" [ "metal-Au-k" ] "float roughness" [ 0.04 ]
    MakeNamedMaterial "b" "string type" [ "conductor" ] "rgb eta" [ 0.2 0.9 1.1 ]
        "rgb k" [ 3.9 2.4 2.1 ] "float roughness" [ 0.04 ] "bool remaproughness" false
    MakeNamedMaterial "c" "string type" [ "dielectric" ] "spectrum eta" "glass-BK7"
    MakeNamedMaterial "d" "string type" [ "coateddiffuse" ] "rgb reflectance" [ 0.5 0.2 0.1 ]
        "float roughness" [ 0.09 ] "float thickness" [ 0.01 ]
    MakeNamedMaterial "e" "string type" [ "hair" ]
    NamedMaterial "a" Shape "sphere"
    NamedMaterial "b" Shape "sphere"
    NamedMaterial "c" Shape "sphere"
    NamedMaterial "d" Shape "sphere"
    NamedMaterial "e" Shape "sphere")",
                                &warnings);
  const json& o = scene["objects"];
  EXPECT_NEAR(o[0]["material"]["roughness"].get<float>(), 0.2f, 1e-6f);  // α = √roughness
  EXPECT_NEAR(vec(o[0]["material"]["eta"]).x, 0.143f, 1e-6f);
  EXPECT_NEAR(o[1]["material"]["roughness"].get<float>(), 0.04f, 1e-6f);  // not remapped
  EXPECT_NEAR(o[2]["material"]["ior"].get<float>(), 1.5168f, 1e-6f);
  EXPECT_EQ(o[2]["material"]["transmit"], 1);
  EXPECT_NEAR(o[3]["material"]["coat"]["roughness"].get<float>(), 0.3f, 1e-6f);
  EXPECT_NEAR(o[3]["material"]["coat"]["ior"].get<float>(), 1.5f, 1e-6f);
  EXPECT_EQ(o[4]["material"]["diffuse"], 0.5);  // the stand-in, with a warning naming it
  bool hair = false, thickness = false;
  for (const std::string& w : warnings) {
    hair |= w.find("\"hair\"") != std::string::npos && w.find("scene.pbrt:") != std::string::npos;
    thickness |= w.find("thickness") != std::string::npos;
  }
  EXPECT_TRUE(hair);
  EXPECT_FALSE(thickness);  // the coat's thickness has no meaning for Kousen's single coat
}

// The centre of a 4 × 4 image, looking up +y from y = -2, of an emitting `shape` (L = 1) after
// the light's `attributes`.
float glowSeenFromBelow(const std::string& attributes, const std::string& shape) {
  const json scene = importText(R"(LookAt 0 -2 0  0 0 0  0 0 1
    Camera "perspective" "float fov" [ 20 ]
    Film "rgb" "integer xresolution" [ 4 ] "integer yresolution" [ 4 ]
    Sampler "sobol" "integer pixelsamples" [ 1 ]
    Integrator "path" "integer maxdepth" [ 1 ]
    WorldBegin
    AttributeBegin
      AreaLightSource "diffuse" "rgb L" [ 1 1 1 ] )" +
                                attributes + "\n" + shape + "\nAttributeEnd");
  return render(scene).at(2, 2).r;
}

TEST(PbrtImport, AreaLightsEmitOnThePbrtSide) {
  // A quad at y = 1 whose winding faces +y, seen from below: dark unless ReverseOrientation
  // turns its front down, or it is two-sided.
  auto seenFromBelow = [](const std::string& attributes) {
    return glowSeenFromBelow(attributes, R"(Shape "trianglemesh"
        "point3 P" [ -1 1 -1  -1 1 1  1 1 1  1 1 -1 ] "integer indices" [ 0 1 2  0 2 3 ])");
  };
  EXPECT_EQ(seenFromBelow(""), 0);
  EXPECT_NEAR(seenFromBelow("ReverseOrientation"), 1, 1e-6f);
  EXPECT_NEAR(seenFromBelow("\"bool twosided\" true"), 1, 1e-6f);
}

// Disks and cylinders stay analytic, with every parameter pbrt gives them, and emit on
// pbrt's side: the object-space +z of a disk (ReverseOrientation turns it over).
// An object's disks and cylinders are placed by each instance: their own transform, then the
// instance's.
TEST(PbrtImport, InstancedQuadricsFollowTheInstance) {
  std::vector<std::string> warnings;
  const json scene = importText(R"(WorldBegin
    ObjectBegin "wheel"
      Translate 0 0 1
      Shape "disk" "float radius" [ 0.5 ]
    ObjectEnd
    Translate 5 0 0
    ObjectInstance "wheel")",
                                &warnings);
  const json& disk = scene["objects"][0];
  ASSERT_EQ(disk["type"], "disk");
  ASSERT_EQ(disk["transform"].size(), 2u);
  EXPECT_EQ(disk["transform"][0]["matrix"][2][3], 1);  // its own, then the instance's
  EXPECT_EQ(disk["transform"][1]["matrix"][0][3], 5);
  EXPECT_TRUE(warnings.empty()) << warnings[0];
}

TEST(PbrtImport, QuadricsStayAnalyticAndEmitOnThePbrtSide) {
  const json shapes = importText(R"(WorldBegin
    Shape "disk" "float height" [ 0.5 ] "float radius" [ 2 ] "float innerradius" [ 1 ]
        "float phimax" [ 270 ]
    Translate 1 0 0
    Shape "cylinder" "float radius" [ 0.5 ] "float zmin" [ -2 ] "float zmax" [ 3 ])");
  const json& disk = shapes["objects"][0];
  EXPECT_EQ(disk["type"], "disk");
  EXPECT_EQ(vec(disk["center"]), (Vec3{0, 0, 0.5f}));
  EXPECT_EQ(vec(disk["normal"]), (Vec3{0, 0, 1}));
  EXPECT_EQ(disk["radius"], 2);
  EXPECT_EQ(disk["inner_radius"], 1);
  EXPECT_EQ(disk["phi_max"], 270);
  EXPECT_FALSE(disk.contains("transform"));
  const json& cylinder = shapes["objects"][1];
  EXPECT_EQ(cylinder["type"], "cylinder");
  EXPECT_EQ(vec(cylinder["p0"]), (Vec3{0, 0, -2}));
  EXPECT_EQ(vec(cylinder["p1"]), (Vec3{0, 0, 3}));
  EXPECT_EQ(cylinder["radius"], 0.5);
  EXPECT_TRUE(cylinder.contains("transform"));
  // A disk at y = 1 whose +z is turned to -y, towards the camera.
  auto seenFromBelow = [](const std::string& attributes) {
    return glowSeenFromBelow(
        attributes, "Translate 0 1 0\nRotate 90 1 0 0\nShape \"disk\" \"float radius\" [ 5 ]");
  };
  EXPECT_NEAR(seenFromBelow(""), 1, 1e-6f);  // +z turned to -y, towards the camera
  EXPECT_EQ(seenFromBelow("ReverseOrientation"), 0);
}

TEST(PbrtImport, ObjectInstancesPlaceTheirShapesAgain) {
  // A one-triangle object placed twice: a mesh definition and two instances whose transforms
  // are the CTMs at ObjectInstance; the object's own CTM stays with the definition.
  const json scene = importText(R"(WorldBegin
    ObjectBegin "tri"
      Translate 0 0 1
      Shape "trianglemesh" "point3 P" [ 0 0 0  1 0 0  0 1 0 ] "integer indices" [ 0 1 2 ]
    ObjectEnd
    ObjectInstance "tri"
    Translate 5 0 0
    ObjectInstance "tri")");
  ASSERT_EQ(scene["meshes"].size(), 1u);
  const json& def = scene["meshes"]["tri#0"];
  EXPECT_FLOAT_EQ(def["transform"][0]["matrix"][2][3].get<float>(), 1);
  ASSERT_EQ(scene["objects"].size(), 2u);
  EXPECT_EQ(scene["objects"][0]["of"], "tri#0");
  EXPECT_FLOAT_EQ(scene["objects"][1]["transform"][0]["matrix"][0][3].get<float>(), 5);
  const Scene s = loadSceneFromJson(scene, "imported", fs::temp_directory_path(), nullptr);
  EXPECT_EQ(s.shapes.size(), 3u);  // the mesh once, two instances
}

TEST(PbrtImport, IncludesResolveBesideTheFileAndCyclesAreRefused) {
  test::writeTemp(kScratch, "part.pbrt", "Shape \"sphere\" \"float radius\" [ 2 ]\n");
  const json scene = importText("WorldBegin\nInclude \"part.pbrt\"\n");
  EXPECT_EQ(scene["objects"][0]["radius"], 2);
  EXPECT_THROW(importText("Include \"loop.pbrt\"\n", nullptr, "loop.pbrt"), InputError);
  // Both files are sources of the scene (its checkpoints' fingerprint hashes them).
  const fs::path main =
      test::writeTemp(kScratch, "main.pbrt", "WorldBegin\nInclude \"part.pbrt\"\n");
  const std::vector<fs::path> sources = importPbrt(main, nullptr).sources;
  ASSERT_EQ(sources.size(), 2u);
  EXPECT_EQ(sources[0], main);
  EXPECT_EQ(sources[1].filename(), "part.pbrt");
}

// What only validate() can judge (ranges, relations) is judged on the description the importer
// filled, and the message names the pbrt file, the line and the construct.
TEST(PbrtImport, ValidationNamesThePbrtLine) {
  auto message = [](const std::string& text) {
    try {
      loadSceneFromDescription(importPbrt(test::writeTemp(kScratch, "bad.pbrt", text), nullptr),
                               scratchDir(), nullptr);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string bad = test::writeTemp(kScratch, "bad.pbrt", "").string();
  EXPECT_EQ(message("WorldBegin\n\nShape \"sphere\" \"float radius\" [ -1 ]\n"),
            bad + ":3: sphere.radius: must be > 0, got -1");
  EXPECT_EQ(
      message("WorldBegin\nShape \"disk\" \"float radius\" [ 1 ] \"float innerradius\" [ 2 ]\n"),
      bad + ":2: disk.inner_radius: must be < radius (1), got 2");
  // Numbers a float cannot hold, or too large to square in one, wherever they are.
  EXPECT_EQ(message("WorldBegin\nTranslate 1e39 0 0\nShape \"disk\"\n"),
            bad +
                ":3: disk.transform[0].matrix[0][3]: expected a finite number of magnitude at "
                "most 1e18, got inf");
  EXPECT_EQ(message("WorldBegin\nShape \"trianglemesh\" \"point3 P\" [ 0 0 0 1 0 0 0 1e20 0 ]\n"),
            bad +
                ":2: trianglemesh.positions[7]: expected a finite number of magnitude at most "
                "1e18, got 1e+20");
  EXPECT_EQ(
      message("Sampler \"sobol\" \"integer pixelsamples\" [ 4 ]\nFilm \"rgb\"\n"
              "  \"integer xresolution\" [ 100000 ]\nWorldBegin\n"),
      bad + ":2: Film.width: 100000 is past the limit of 32768; " + Limits::hint("resolution"));
}

TEST(PbrtImport, ErrorsNameTheFileAndLine) {
  auto message = [](const std::string& text) {
    try {
      importText(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("WorldBegin\n\nShape \"plymesh\" \"string filename\" \"missing.ply\"\n")
                .find("scene.pbrt:3: plymesh: cannot read"),
            std::string::npos);
  EXPECT_NE(message("WorldBegin\nNamedMaterial \"nope\"\n").find("scene.pbrt:2:"),
            std::string::npos);
  EXPECT_NE(message("Frobnicate 1 2 3\n").find("unknown directive 'Frobnicate'"),
            std::string::npos);
  EXPECT_NE(message("Translate 1 2\n").find("Translate expects 3 numbers"), std::string::npos);
  EXPECT_NE(message("Shape \"sphere\" \"float radius\" [ 1\n").find("not closed"),
            std::string::npos);
}

// Every pbrt scene of the shared data, tiny: it imports, loads and renders, finite and lit.
TEST(PbrtImport, SharedScenesRender) {
  const fs::path root = KOUSEN_SHARED_DIR "/data/bitterli";
  if (!fs::is_directory(root)) GTEST_SKIP() << "no " << root << " (../shared/data is absent)";
  int scenes = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".pbrt") continue;
    ++scenes;
    SCOPED_TRACE(entry.path().string());
    test::expectRendersLit(json(writeSceneJson(importPbrt(entry.path(), nullptr))), entry.path());
  }
  EXPECT_GE(scenes, 4);
}

TEST(PbrtImport, BitterliCornellBoxHasTheRedWallOnTheLeft) {
  const fs::path file = KOUSEN_SHARED_DIR "/data/bitterli/cornell-box/scene-v4.pbrt";
  if (!fs::is_regular_file(file)) GTEST_SKIP() << "no " << file;
  json j = writeSceneJson(importPbrt(file, nullptr));
  j["image"]["width"] = 32, j["image"]["height"] = 32, j["image"]["spp"] = 16;
  const Scene s = loadSceneFromJson(j, file.string(), file.parent_path(), nullptr);
  const Image img = test::renderWith(s, PathIntegrator(s), 2).image;
  Rgb left{0.0f}, right{0.0f};  // the outermost columns, middle rows: the side walls
  for (int y = 12; y < 20; ++y) left += img.at(0, y), right += img.at(31, y);
  EXPECT_GT(left.r, 2 * left.g);    // red
  EXPECT_GT(right.g, 2 * right.r);  // green
}

}  // namespace
}  // namespace kousen
