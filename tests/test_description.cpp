// The scene description between the readers and the builder: JSON → description → JSON gives
// every scene back, validate() judges a description whatever filled it, and the name tables
// suggest what a typo meant.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "kousen/scene/json_reader.h"
#include "kousen/scene/json_writer.h"
#include "kousen/scene/overrides.h"
#include "kousen/scene/scene_loader.h"
#include "kousen/scene/validate.h"
#include "kousen/util/error.h"
#include "kousen/util/names.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;

std::string readText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Equal as JSON values, numbers compared as the floats the scene holds; "" when equal, else
// the JSON path of the first difference.
template <class A, class B>
std::string difference(const A& a, const B& b, const std::string& path = "") {
  if (a.is_number() && b.is_number())
    return float(a.template get<double>()) == float(b.template get<double>()) ? "" : path;
  if (a.type() != b.type()) return path + " (type)";
  if (a.is_object()) {
    if (a.size() != b.size()) return path + " (keys)";
    for (const auto& [key, value] : a.items()) {
      if (!b.contains(key)) return path + "." + key + " (missing)";
      if (auto d = difference(value, b.at(key), path + "." + key); !d.empty()) return d;
    }
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return path + " (size)";
    for (size_t i = 0; i < a.size(); ++i)
      if (auto d = difference(a[i], b[i], path + "[" + std::to_string(i) + "]"); !d.empty())
        return d;
    return "";
  }
  return a == b ? "" : path;
}

TEST(Description, JsonRoundTripIsTheIdentityOnEveryScene) {
  size_t scenes = 0;
  for (const auto& entry : fs::recursive_directory_iterator(KOUSEN_SOURCE_DIR "/scenes")) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    const std::string text = readText(entry.path());
    const SceneDescription d = readSceneJson(text, entry.path().string());
    validate(d, Limits{});
    const auto written = writeSceneJson(d);
    EXPECT_EQ(difference(nlohmann::json::parse(text), written), "");
    // What was written reads back to the same description, and so writes the same text.
    EXPECT_EQ(writeSceneJson(readSceneJson(written.dump(), "written")).dump(), written.dump());
    ++scenes;
  }
  EXPECT_GE(scenes, 15u);
}

// Every spelling the format allows survives: greys as one number, a filter by name, uniform
// scales, inline materials, inline meshes, optional keys left out.
TEST(Description, KeepsEachValueAsWritten) {
  const std::string text = R"({
    "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
    "image": {"width": 8, "height": 6, "filter": "tent"},
    "render": {"integrator": "path", "seed": 18446744073709551615},
    "background": 0.25,
    "materials": {"red": {"diffuse": [0.9, 0.1, 0.1], "emission_sides": "both"}},
    "meshes": {"quad": {"positions": [0, 0, 0, 1, 0, 0, 1, 1, 0], "indices": [0, 1, 2]}},
    "objects": [
      {"type": "sphere", "center": [0, 0, 0], "radius": 0.1, "material": "red"},
      {"type": "instance", "of": "quad", "transform": [{"scale": 2}, {"rotate": {"axis": [0, 1, 0], "degrees": 30}}]},
      {"type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "material": {"diffuse": 0.5}},
      {"type": "cylinder", "p0": [0, 0, 0], "p1": [0, 1, 0], "radius": 0.25, "phi_max": 90,
       "material": "red", "transform": [{"matrix": [[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}]},
      {"type": "disk", "center": [0, 2, 0], "normal": [0, -1, 0], "radius": 1, "inner_radius": 0.5,
       "material": {"emission": [4, 3, 2], "emission_sides": "back"}},
      {"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "material": "red",
       "transform": [{"translate": [0, 0, -4]}, {"scale": [1, 2, 1]}]}
    ],
    "lights": [{"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "intensity": [5, 5, 5],
                "angle": 30, "inner_angle": 20, "attenuation": [1, 0, 0.1]}]})";
  const auto written = writeSceneJson(readSceneJson(text, "inline.json"));
  EXPECT_EQ(difference(nlohmann::json::parse(text), written), "");
  EXPECT_EQ(written["background"].dump(), "0.25");
  EXPECT_EQ(written["image"]["filter"], "tent");
  EXPECT_EQ(written["objects"][0]["radius"].dump(), "0.1");  // the float's shortest decimal
  EXPECT_EQ(written["render"]["seed"].get<uint64_t>(), 18446744073709551615u);
  EXPECT_FALSE(written["camera"].contains("up"));
}

// validate() needs no JSON: a description filled by any reader is judged by the same checks,
// and the message names where the reader says the value came from.
TEST(Description, ValidateNamesTheOriginItIsGiven) {
  SceneDescription d;
  d.at = {"scene.pbrt", ""};
  d.camera.at = {"scene.pbrt", "line 2: LookAt"};
  d.camera.eye = {0, 0, 5};
  d.camera.lookAt = Vec3{0, 0, 0};
  SphereDesc s;
  s.at = {"scene.pbrt", "line 7: sphere"};
  s.radius = -2;
  s.material.at = s.at.child("material");
  s.material.ref = MaterialDesc{};
  d.objects.push_back(s);
  try {
    validate(d, Limits{});
    FAIL() << "a negative radius passed";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "scene.pbrt: line 7: sphere.radius: must be > 0, got -2");
  }
  std::get<SphereDesc>(d.objects[0]).radius = 2;
  EXPECT_NO_THROW(validate(d, Limits{}));
  d.camera.lookAt = d.camera.eye;
  EXPECT_THROW(validate(d, Limits{}), InputError);
}

// Limits are validate()'s too: the same message for a setting past one, whatever the source.
TEST(Description, LimitsAreValidated) {
  const SceneDescription d = readSceneJson(
      std::string(R"({"camera": {"eye": [0, 0, 1], "view": [0, 0, -1]}, "image": {"spp": 500},
                      "objects": []})"),
      "s.json");
  Limits limits;
  EXPECT_NO_THROW(validate(d, limits));
  limits.spp = 100;
  try {
    validate(d, limits);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.json: image.spp: 500 is past the limit of 100"),
              std::string::npos)
        << e.what();
  }
}

// The analytic shapes in a scene: placed where their keys say, and refused with the key named
// when their values contradict each other.
TEST(Description, CylinderDiskAndBoxBuildWhereTheirKeysSay) {
  const std::string camera = R"("camera": {"eye": [0, 0, 10], "look_at": [0, 0, 0]}, )";
  const Scene scene = loadSceneFromText("{" + camera + R"("objects": [
        {"type": "disk", "center": [0, 0, -3], "normal": [0, 0, 1], "radius": 1,
         "inner_radius": 0.5, "material": {}},
        {"type": "cylinder", "p0": [5, 0, -1], "p1": [5, 0, 1], "radius": 0.5, "phi_max": 180,
         "material": {}},
        {"type": "box", "min": [-1, -1, 4], "max": [1, 1, 5], "material": {},
         "transform": [{"translate": [10, 0, 0]}]}]})",
                                        "shapes.json", ".", nullptr);
  auto tAlong = [&](const Vec3& o, const Vec3& d) {
    const auto hit = scene.aggregate->intersect({o, d});
    return hit ? hit->shapeHit.t : -1.0f;
  };
  EXPECT_FLOAT_EQ(tAlong({0.75f, 0, 0}, {0, 0, -1}), 3);  // the disk's ring
  EXPECT_EQ(tAlong({0.25f, 0, 0}, {0, 0, -1}), -1);       // its hole
  EXPECT_FLOAT_EQ(tAlong({5, 3, 0}, {0, -1, 0}), 2.5f);   // the cylinder's half at y > 0
  EXPECT_FLOAT_EQ(tAlong({10, 0, 10}, {0, 0, -1}), 5);    // the moved box's top
  auto message = [&](const std::string& object) {
    try {
      loadSceneFromText("{" + camera + R"("objects": [)" + object + "]}", "bad.json", ".", nullptr);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"type": "disk", "center": [0, 0, 0], "normal": [0, 0, 1], "radius": 1,
                        "inner_radius": 1, "material": {}})"),
            "bad.json: objects[0].inner_radius: must be < radius (1), got 1");
  EXPECT_EQ(message(R"({"type": "cylinder", "p0": [0, 0, 0], "p1": [0, 0, 0], "radius": 1,
                        "material": {}})"),
            "bad.json: objects[0].p1: equals p0: the cylinder has no axis");
  EXPECT_EQ(message(R"({"type": "box", "min": [0, 0, 0], "max": [1, 0, 1], "material": {}})"),
            "bad.json: objects[0].max: must exceed min on every axis; on y it is 0 ≤ 0");
  EXPECT_EQ(message(R"({"type": "disk", "center": [0, 0, 0], "normal": [0, 0, 0], "radius": 1,
                        "material": {}})"),
            "bad.json: objects[0].normal: must not be the zero vector");
}

// -D path=value: keys made on the way, indices checked, the value read as JSON or else a string.
TEST(Overrides, SetAValueByItsPath) {
  nlohmann::json scene = nlohmann::json::parse(
      R"({"camera": {"fov": 40}, "objects": [{"type": "sphere", "radius": 1}]})");
  applyOverride(scene, parseOverride("camera.fov=30"), "s.json");
  applyOverride(scene, parseOverride("objects[0].material.roughness=0.25"), "s.json");
  applyOverride(scene, parseOverride("render.integrator=path"), "s.json");
  applyOverride(scene, parseOverride("image={\"width\": 8, \"height\": 4}"), "s.json");
  EXPECT_EQ(scene["camera"]["fov"], 30);
  EXPECT_EQ(scene["objects"][0]["material"]["roughness"], 0.25);
  EXPECT_EQ(scene["render"]["integrator"], "path");  // not JSON: a string
  EXPECT_EQ(scene["image"]["height"], 4);
  auto refused = [&](const std::string& argument, const std::string& why) {
    try {
      applyOverride(scene, parseOverride(argument), "s.json");
      ADD_FAILURE() << argument << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  refused("objects[1].radius=2", "s.json: -D objects[1].radius: 'objects' has 1 element, no [1]");
  refused("camera.fov.x=1", "'camera.fov' is number, not an object");
  refused("camera[0]=1", "'camera' is not a list");
  refused("objects[x]=1", "expected an index");
  refused("camera..fov=1", "an empty key");
  EXPECT_THROW(parseOverride("camera.fov"), InputError);
  EXPECT_THROW(parseOverride("=3"), InputError);
  EXPECT_TRUE(isParameterName("spp"));
  EXPECT_FALSE(isParameterName("image.spp"));
}

TEST(Names, SuggestATypoOnly) {
  const std::string_view names[] = {"whitted", "path"};
  EXPECT_EQ(closestName("pth", names), "path");
  EXPECT_EQ(closestName("Whited", names), "whitted");
  EXPECT_EQ(closestName("photon", names), std::nullopt);
  EXPECT_EQ(closestName("p", names), std::nullopt);  // one letter is not a typo of anything
  EXPECT_EQ(unknownNameMessage("integrator", "pth", names),
            "unknown integrator 'pth' (did you mean 'path'?); available: whitted, path");
  EXPECT_EQ(unknownNameMessage("integrator", "photon", names),
            "unknown integrator 'photon'; available: whitted, path");
  EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
}

// Each enum's table reads and writes the same words, and every scene word has a value.
TEST(Names, TablesReadWhatTheyWrite) {
  for (const auto& [name, value] : Names<IntegratorKind>::kAll) {
    EXPECT_EQ(valueNamed<IntegratorKind>(name), value);
    EXPECT_EQ(nameOf(value), name);
  }
  for (const auto& [name, value] : Names<Metaballs::Kernel>::kAll)
    EXPECT_EQ(nameOf(*valueNamed<Metaballs::Kernel>(name)), name);
  EXPECT_EQ(valueNamed<Distribution>("phong"), std::nullopt);
}

TEST(Names, TyposInScenesGetSuggestions) {
  auto message = [](const std::string& text) {
    try {
      readSceneJson(text, "t.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"camera": {"eye": [0, 0, 1], "view": [0, 0, -1]},
                        "render": {"integrator": "paht"}, "objects": []})"),
            "t.json: render.integrator: unknown integrator 'paht' (did you mean 'path'?); "
            "available: whitted, path");
  EXPECT_EQ(message(R"({"camera": {"eye": [0, 0, 1], "view": [0, 0, -1]},
                        "objects": [{"type": "sphear"}]})"),
            "t.json: objects[0].type: unknown object type 'sphear' (did you mean 'sphere'?); "
            "available: sphere, plane, triangle, mesh, instance, metaballs, cylinder, disk, box");
}

}  // namespace
}  // namespace kousen
