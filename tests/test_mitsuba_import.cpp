// Mitsuba 3 import: its conventions (right-handed look_at, fov axes, transforms in document
// order, max_depth counting the camera ray, named indices and metals, plastic as a coat),
// forward references and includes, $-parameters, errors with file and line; the real scenes
// under ../shared/data (skipped when absent).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "kousen/image/image_io.h"
#include "kousen/render/aov.h"
#include "kousen/render/path.h"
#include "kousen/scene/json_writer.h"
#include "kousen/scene/mitsuba_import.h"
#include "kousen/scene/scene_loader.h"
#include "kousen/util/error.h"
#include "test_util.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kScratch = "MitsubaImport";
fs::path scratchDir() { return test::tempDir(kScratch); }

json importXml(const std::string& body, std::vector<std::string>* warnings = nullptr,
               const std::string& name = "scene.xml") {
  return json(writeSceneJson(importMitsuba(
      test::writeTemp(kScratch, name, "<scene version=\"3.0.0\">\n" + body + "\n</scene>\n"),
      warnings)));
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
    for (int x = 0; x < 16; ++x) (x < 8 ? left : right) += img.at(x, y).r;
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
  EXPECT_GT(s.environment->radiance({0, 0, -1}).r, 0.4f);
  EXPECT_LT(s.environment->radiance({0, 0, 1}).r, 1e-6f);
}

// Mitsuba's Cornell box comes in a spectral and an RGB version (the RGB one with Mitsuba's own
// reduction of the spectral reflectances, fragments/bsdfs-rgb.xml): the spectral one's walls
// import as the RGB one's colours.
TEST(MitsubaImport, TheSpectralCornellBoxHasTheRgbVersionsColours) {
  const fs::path cbox = KOUSEN_SHARED_DIR "/data/mitsuba-data/scenes/cbox/cbox.xml";
  if (!fs::exists(cbox)) GTEST_SKIP() << cbox << " is not there";
  const json scene = writeSceneJson(importMitsuba(cbox, nullptr));
  const std::pair<const char*, Vec3> walls[] = {
      {"cbox_floor", {0.885809f, 0.698859f, 0.666422f}},
      {"cbox_redwall", {0.570068f, 0.0430135f, 0.0443706f}},
      {"cbox_greenwall", {0.105421f, 0.37798f, 0.076425f}}};
  for (const auto& [name, rgb] : walls) {
    int found = 0;
    for (const json& o : scene["objects"])
      if (o.contains("file") && o["file"].get<std::string>().find(name) != std::string::npos) {
        ++found;
        const Vec3 got = vec(o["material"]["diffuse"]);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], rgb[c], 1e-3) << name << " channel " << c;
      }
    EXPECT_EQ(found, 1) << name;
  }
}

// A sphere of radius 1 ten units straight ahead covers π·(k·tan α)² pixels, α = asin(1/10)
// its angular radius and k the pixels per unit of the image plane at distance 1: the diagonal's
// d/(2 tan(fov/2)) for a focal length (Mitsuba's default 50 mm on 35 mm film: a 46.8° fov
// along the diagonal), w/(2 tan(fov/2)) for an fov along x, h/(2 tan(fov/2)) along y. Counted
// as the hit mask's coverage at 64 samples a pixel: within 1% for square, wide and tall images.
TEST(MitsubaImport, TheCameraCoversWhatItsFovOrFocalLengthGives) {
  struct Camera {
    const char* xml;
    double degrees;  // the fov, or 0 for a focal length of `mm` along the diagonal
    double mm;
    const char* axis;  // x, y, diagonal, smaller, larger
  };
  const Camera cameras[] = {
      {"", 0, 50, "diagonal"},
      {R"(<string name="focal_length" value="35mm"/>)", 0, 35, "diagonal"},
      {R"(<float name="fov" value="30"/>)", 30, 0, "x"},
      {R"(<float name="fov" value="30"/><string name="fov_axis" value="y"/>)", 30, 0, "y"},
      {R"(<float name="fov" value="30"/><string name="fov_axis" value="diagonal"/>)", 30, 0,
       "diagonal"},
      {R"(<float name="fov" value="25"/><string name="fov_axis" value="smaller"/>)", 25, 0,
       "smaller"},
      {R"(<float name="fov" value="40"/><string name="fov_axis" value="larger"/>)", 40, 0,
       "larger"}};
  const double pi = std::numbers::pi, tanAlpha = std::tan(std::asin(0.1));
  for (const auto& [w, h] : {std::pair{64, 64}, std::pair{96, 54}, std::pair{54, 96}})
    for (const Camera& c : cameras) {
      const json scene = importXml(fmt::format(R"(<sensor type="perspective">{}
        <transform name="to_world"><lookat origin="0, 0, 10" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="{}"/><integer name="height" value="{}"/></film>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler></sensor>
        <shape type="sphere"><float name="radius" value="1"/></shape>)",
                                               c.xml, w, h));
      const double t =
          c.degrees > 0 ? std::tan(c.degrees * pi / 360) : std::hypot(36.0, 24.0) / (2 * c.mm);
      std::string axis = c.axis;
      if (axis == "smaller") axis = w > h ? "y" : "x";
      if (axis == "larger") axis = w > h ? "x" : "y";
      const double k = axis == "x"   ? w / (2 * t)
                       : axis == "y" ? h / (2 * t)
                                     : std::hypot(w, h) / (2 * t);
      const double expected = pi * (k * tanAlpha) * (k * tanAlpha);
      const Scene s = loadSceneFromJson(scene, "imported", scratchDir(), nullptr);
      const Image mask = test::renderWith(s, AovIntegrator(s, Aov::kHitmask), 2).image;
      double covered = 0;
      for (const Rgb& p : mask.pixels) covered += p.r;
      EXPECT_NEAR(covered, expected, 0.01 * expected) << w << "x" << h << " " << c.xml;
    }
}

// moment and aov write their inner integrator's image: the scene imports as that integrator.
TEST(MitsubaImport, MomentAndAovRenderTheirInnerIntegrator) {
  for (const char* outer : {"moment", "aov"})
    for (const auto& [inner, depth] :
         {std::pair{R"(<integrator type="direct"/>)", 1},
          std::pair{R"(<integrator type="path"><integer name="max_depth" value="4"/></integrator>)",
                    3}}) {
      std::vector<std::string> warnings;
      const json scene = importXml(fmt::format(R"(<integrator type="{}">
          <string name="aovs" value="dd.y:depth"/>{}</integrator>)",
                                               outer, inner),
                                   &warnings);
      EXPECT_EQ(scene["render"]["integrator"], "path") << outer;
      EXPECT_EQ(scene["render"]["max_depth"], depth) << outer << " " << inner;
      EXPECT_TRUE(warnings.empty()) << outer << ": " << (warnings.empty() ? "" : warnings[0]);
    }
}

// Sampled spectra as Mitsuba's RGB variants reduce them, against this test's own reading of
// the CIE 1931 tables (colord's file, parsed here) and its own quadratures: a flat spectrum, a
// narrow band, a smooth one, and the Cornell box's white, red, green and light (from Mitsuba's
// cbox.xml, when ../shared is there), as reflectances and as emitters.
TEST(MitsubaImport, SpectraAreReducedByTheColourMatchingFunctions) {
  std::ifstream file(KOUSEN_CIE1931_CMF);
  ASSERT_TRUE(file) << KOUSEN_CIE1931_CMF;
  std::string text((std::istreambuf_iterator<char>(file)), {});
  const size_t begin = text.find("\nBEGIN_DATA\n");
  ASSERT_NE(begin, std::string::npos);
  std::istringstream data(text.substr(begin + 12));
  std::vector<double> cmf[3];
  for (auto& row : cmf)
    for (int i = 0; i < 95; ++i) {
      double v;
      ASSERT_TRUE(data >> v);
      row.push_back(v);
    }
  auto linear = [](const std::vector<std::pair<double, double>>& s, double x) {
    if (x < s.front().first || x > s.back().first) return 0.0;
    for (size_t i = 1; i < s.size(); ++i)
      if (x <= s[i].first)
        return s[i - 1].second + (s[i].second - s[i - 1].second) * (x - s[i - 1].first) /
                                     (s[i].first - s[i - 1].first);
    return s.back().second;
  };
  // ∫ spectrum · CMF dλ over 360–830 nm: Mitsuba's rule (the CMFs at 1000 points, each
  // weighted 470/1000 nm), or the trapezoid rule at 0.1 nm, close to the exact integral.
  auto expected = [&](const std::vector<std::pair<double, double>>& s, bool bounded,
                      bool mitsubasRule) {
    double xyz[3] = {0, 0, 0};
    const int n = mitsubasRule ? 1000 : 4701;
    for (int k = 0; k < n; ++k) {
      const double x = 360 + 470.0 * k / (n - 1);
      const double weight = mitsubasRule ? 0.47 : (k == 0 || k == n - 1 ? 0.05 : 0.1);
      const double t = (x - 360) / 5;
      const int i = std::min(int(t), 93);
      for (int c = 0; c < 3; ++c)
        xyz[c] += weight * linear(s, x) * ((1 - (t - i)) * cmf[c][i] + (t - i) * cmf[c][i + 1]);
    }
    for (double& v : xyz) v /= 106.7502593994140625;
    Vec3 rgb{float(3.240479 * xyz[0] - 1.537150 * xyz[1] - 0.498535 * xyz[2]),
             float(-0.969256 * xyz[0] + 1.875991 * xyz[1] + 0.041556 * xyz[2]),
             float(0.055648 * xyz[0] - 0.204043 * xyz[1] + 1.057311 * xyz[2])};
    for (int c = 0; c < 3; ++c) rgb[c] = std::max(0.0f, bounded ? std::min(1.0f, rgb[c]) : rgb[c]);
    return rgb;
  };
  std::vector<std::vector<std::pair<double, double>>> spectra = {
      {{360, 1}, {830, 1}},            // flat
      {{540, 0}, {545, 2}, {550, 0}},  // a narrow band
      {{400, 0.2}, {550, 0.9}, {700, 0.1}}};
  // The Cornell box's own spectra (its white, red and green walls and the light), when there.
  const fs::path cbox = KOUSEN_SHARED_DIR "/data/mitsuba-data/scenes/cbox/cbox.xml";
  if (std::ifstream in(cbox); in) {
    const std::string xml((std::istreambuf_iterator<char>(in)), {});
    for (size_t at = 0; (at = xml.find("<spectrum name=", at)) != std::string::npos; ++at) {
      const size_t v = xml.find("value=\"", at) + 7;
      std::string pairs = xml.substr(v, xml.find('"', v) - v);
      std::replace(pairs.begin(), pairs.end(), ',', ' ');
      std::istringstream list(pairs);
      std::vector<std::pair<double, double>> spectrum;
      for (std::string pair; list >> pair;)
        spectrum.emplace_back(std::stod(pair.substr(0, pair.find(':'))),
                              std::stod(pair.substr(pair.find(':') + 1)));
      spectra.push_back(spectrum);
    }
    EXPECT_GE(spectra.size(), 3u + 5);
  } else {
    std::cout << "skipped the Cornell box's spectra: " << cbox << " is not there\n";
  }
  for (size_t i = 0; i < spectra.size(); ++i)
    for (const bool emitter : {false, true}) {
      std::string pairs;
      for (const auto& [l, v] : spectra[i])
        pairs += fmt::format("{}{}:{}", pairs.empty() ? "" : ", ", l, v);
      const json scene = importXml(
          emitter
              ? fmt::format(
                    R"(<shape type="sphere"><emitter type="area"><spectrum name="radiance" value="{}"/></emitter></shape>)",
                    pairs)
              : fmt::format(
                    R"(<shape type="sphere"><bsdf type="diffuse"><spectrum name="reflectance" value="{}"/></bsdf></shape>)",
                    pairs));
      const json& m = scene["objects"][0]["material"];
      const Vec3 got = vec(emitter ? m["emission"] : m["diffuse"]);
      // Mitsuba's rule to a float's rounding; the integral itself to 1.5e-3, relative (the rule
      // weighs 1000 points spaced 470/999 nm by 470/1000 nm each: 0.1% low).
      const Vec3 rule = expected(spectra[i], !emitter, true),
                 integral = expected(spectra[i], !emitter, false);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(got[c], rule[c], 2e-6 * std::max(1.0f, rule[c]))
            << "spectrum " << i << (emitter ? " (emitter)" : "") << " channel " << c;
        EXPECT_NEAR(got[c], integral[c], 1.5e-3 * std::max(1.0f, integral[c]))
            << "spectrum " << i << (emitter ? " (emitter)" : "") << " channel " << c;
      }
    }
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
  // Mitsuba's default distribution is Beckmann, kept as such (no warning); GGX when asked for.
  EXPECT_EQ(o[0]["material"]["distribution"], "beckmann");
  EXPECT_FALSE(o[2]["material"].contains("distribution"));
  bool beckmann = false, hair = false;
  for (const std::string& w : warnings) {
    beckmann |= w.find("Beckmann") != std::string::npos;
    hair |= w.find("'hair'") != std::string::npos && w.find("scene.xml:") != std::string::npos;
  }
  EXPECT_FALSE(beckmann);
  EXPECT_TRUE(hair);
}

// Mitsuba's disk, cube and cylinder are analytic shapes placed by to_world, emitting outwards
// unless flip_normals turns them in.
TEST(MitsubaImport, DiskCubeAndCylinderStayAnalytic) {
  const json shapes = importXml(R"(<shape type="disk"/>
    <shape type="cube"><transform name="to_world"><scale value="2"/></transform></shape>
    <shape type="cylinder"><point name="p0" value="0, 1, 0"/><point name="p1" value="0, 3, 0"/>
      <float name="radius" value="0.25"/></shape>)");
  const json& objects = shapes["objects"];
  EXPECT_EQ(objects[0]["type"], "disk");
  EXPECT_EQ(objects[0]["radius"], 1);
  EXPECT_EQ(objects[1]["type"], "box");
  EXPECT_EQ(vec(objects[1]["min"]), Vec3{-1});
  EXPECT_TRUE(objects[1].contains("transform"));
  EXPECT_EQ(objects[2]["type"], "cylinder");
  EXPECT_EQ(vec(objects[2]["p1"]), (Vec3{0, 3, 0}));
  EXPECT_EQ(objects[2]["radius"], 0.25);
  // A glowing cube in front of the camera: its outside faces the camera.
  auto centre = [](const std::string& flip) {
    const json scene = importXml(std::string(kCamera) + R"(
      <integrator type="path"><integer name="max_depth" value="1"/></integrator>
      <shape type="cube">)" + flip +
                                 R"(
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="2"/></emitter>
      </shape>)");
    const Scene s = loadSceneFromJson(scene, "imported", scratchDir(), nullptr);
    return test::renderWith(s, PathIntegrator(s), 1).image.at(8, 4).r;
  };
  EXPECT_NEAR(centre(""), 2, 1e-6f);
  EXPECT_EQ(centre(R"(<boolean name="flip_normals" value="true"/>)"), 0);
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

// What only validate() judges, it judges on the description the importer filled: the message
// names the XML file, the element's line and the value.
TEST(MitsubaImport, ValidationNamesTheXmlLine) {
  const fs::path file = test::writeTemp(kScratch, "bad.xml", R"(<scene version="3.0.0">
  <shape type="sphere"><float name="radius" value="-2"/></shape>
</scene>
)");
  try {
    loadSceneFromDescription(importMitsuba(file, nullptr), scratchDir(), nullptr);
    FAIL() << "a negative radius passed";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ":2: <shape>.radius: must be > 0, got -2");
  }
  const fs::path huge = test::writeTemp(kScratch, "huge.xml", R"(<scene version="3.0.0">
  <shape type="cube"><transform name="to_world"><translate x="1e30"/></transform></shape>
</scene>
)");
  try {
    loadSceneFromDescription(importMitsuba(huge, nullptr), scratchDir(), nullptr);
    FAIL() << "a translation of 1e30 passed";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              huge.string() +
                  ":2: <shape>.transform[0].matrix[0][3]: expected a finite number of "
                  "magnitude at most 1e18, got 1e+30");
  }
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
    test::expectRendersLit(json(writeSceneJson(importMitsuba(entry.path(), nullptr))),
                           entry.path());
    ++rendered;
  }
  EXPECT_GE(rendered, 5);
}

}  // namespace
}  // namespace kousen
