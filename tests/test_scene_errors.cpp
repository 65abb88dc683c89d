// Every documented scene error: one malformed scene each, checked for the file, the JSON path
// of the culprit and what is wrong.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "kousen/util/error.h"
#include "test_util.h"

namespace kousen {
namespace {

const std::string kCamera = R"("camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]})";
const std::string kSphere =
    R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"})";
const std::string kMaterials = R"("materials": {"m": {"type": "phong", "diffuse": 0.5}})";

std::string scene(const std::string& camera = kCamera, const std::string& objects = kSphere,
                  const std::string& extra = "") {
  return "{" + camera + ", " + kMaterials + ", \"objects\": [" + objects + "]" + extra + "}";
}

// The loader must reject `json` with a message naming test.json, `where` and `what`.
void expectError(const std::string& json, const std::string& where, const std::string& what) {
  try {
    test::sceneFromJson(json);
    ADD_FAILURE() << "accepted: " << json;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("test.json"), std::string::npos) << msg;
    EXPECT_NE(msg.find(where), std::string::npos) << "expected place '" << where << "' in: " << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << "expected '" << what << "' in: " << msg;
  }
}

TEST(SceneErrors, AValidSceneLoads) { EXPECT_NO_THROW(test::sceneFromJson(scene())); }

TEST(SceneErrors, JsonSyntaxErrorGivesLineAndColumn) {
  expectError("{\n  \"camera\": {\n    \"eye\": [0, 0 5]\n  }\n}",
              "test.json:3:", "JSON syntax error");
}

TEST(SceneErrors, UnknownKeysAreTypos) {
  expectError(
      scene(kCamera, R"({"type": "sphere", "center": [0,0,0], "radus": 1, "material": "m"})"),
      "objects[0].radus", "did you mean 'radius'");
  expectError(scene(kCamera, kSphere, R"(, "lihgts": [])"), "lihgts", "did you mean 'lights'");
  expectError(scene(kCamera, kSphere, R"(, "frobnicate": 1)"), "frobnicate", "unknown key");
}

TEST(SceneErrors, WrongTypes) {
  expectError(
      scene(kCamera, R"({"type": "sphere", "center": [0,0,0], "radius": "big", "material": "m"})"),
      "objects[0].radius", "expected a number, got a string");
  expectError(
      scene(kCamera, R"({"type": "sphere", "center": [0,0], "radius": 1, "material": "m"})"),
      "objects[0].center", "expected an array of 3 numbers");
  expectError(scene(kCamera, kSphere, R"(, "image": {"width": 10.5})"), "image.width",
              "expected an integer");
  expectError(scene(kCamera, kSphere, R"(, "lights": {})"), "lights", "expected an array");
}

TEST(SceneErrors, MissingRequiredKeys) {
  expectError(R"({"objects": []})", "(top level)", "missing required key 'camera'");
  expectError(scene(kCamera, R"({"type": "sphere", "center": [0,0,0], "material": "m"})"),
              "objects[0]", "missing required key 'radius'");
  expectError(scene(kCamera, R"({"center": [0,0,0], "radius": 1, "material": "m"})"), "objects[0]",
              "missing required key 'type'");
}

TEST(SceneErrors, NonPositiveRadius) {
  expectError(
      scene(kCamera, R"({"type": "sphere", "center": [0,0,0], "radius": -1, "material": "m"})"),
      "objects[0].radius", "must be > 0");
  expectError(
      scene(kCamera, R"({"type": "sphere", "center": [0,0,0], "radius": 0, "material": "m"})"),
      "objects[0].radius", "must be > 0");
}

TEST(SceneErrors, NonPositiveIor) {
  expectError(
      scene(kCamera,
            R"({"type": "sphere", "center": [0,0,0], "radius": 1, "material": {"ior": 0}})"),
      "objects[0].material.ior", "must be > 0");
}

TEST(SceneErrors, NonFiniteNumbers) {
  // JSON has no literal for infinity; a number too large for a float is the way one arrives.
  expectError(
      scene(kCamera, R"({"type": "sphere", "center": [0, 1e39, 0], "radius": 1, "material": "m"})"),
      "objects[0].center[1]", "finite");
}

TEST(SceneErrors, DegenerateCameraVectors) {
  expectError(scene(R"("camera": {"eye": [0, 0, 5], "look_at": [0, 0, 5]})"), "camera.look_at",
              "look_at equals eye");
  expectError(scene(R"("camera": {"eye": [0, 0, 5], "view": [0, 0, 0]})"), "camera.view",
              "zero vector");
  expectError(scene(R"("camera": {"eye": [0, 0, 5], "view": [0, 0, -1], "up": [0, 0, 2]})"),
              "camera.up", "parallel");
  expectError(scene(R"("camera": {"eye": [0, 0, 5], "view": [0, 0, -1], "up": [0, 0, 0]})"),
              "camera.up", "zero vector");
  expectError(scene(R"("camera": {"eye": [0, 5, 0], "view": [0, -1, 0]})"), "camera",
              "give an 'up' vector");
  expectError(scene(R"("camera": {"eye": [0, 0, 5]})"), "camera", "exactly one of 'look_at'");
  expectError(
      scene(
          R"("camera": {"eye": [0, 0, 5], "view": [0, 0, -1], "screen": {"left": 1, "right": 1, "bottom": -1, "top": 1, "distance": 1}})"),
      "camera.screen.right", "differ from left");
}

TEST(SceneErrors, UnknownMaterialName) {
  expectError(
      scene(kCamera, R"({"type": "sphere", "center": [0,0,0], "radius": 1, "material": "gold"})"),
      "objects[0].material", "unknown material 'gold' (defined: 'm')");
}

TEST(SceneErrors, UnknownTypes) {
  expectError(scene(kCamera, R"({"type": "torus"})"), "objects[0].type",
              "unknown object type 'torus'");
  expectError(scene(kCamera, kSphere, R"(, "lights": [{"type": "laser"}])"), "lights[0].type",
              "unknown light type");
  expectError(scene(kCamera, kSphere, R"(, "render": {"integrator": "magic"})"),
              "render.integrator", "unknown integrator");
}

TEST(SceneErrors, CameraWindowAndFov) {
  expectError(
      scene(
          R"("camera": {"eye": [0, 0, 5], "view": [0, 0, -1], "screen": {"left": -1, "right": 1, "bottom": 1, "top": 1, "distance": 1}})"),
      "camera.screen.top", "greater than bottom");
  expectError(
      scene(
          R"("camera": {"eye": [0, 0, 5], "view": [0, 0, -1], "screen": {"left": -1, "right": 1, "bottom": -1, "top": 1, "distance": 0}})"),
      "camera.screen.distance", "must be > 0");
  expectError(
      scene(
          R"("camera": {"eye": [0, 0, 5], "view": [0, 0, -1], "fov": 40, "screen": {"left": -1, "right": 1, "bottom": -1, "top": 1, "distance": 1}})"),
      "camera", "at most one of 'fov' and 'screen'");
  expectError(scene(R"("camera": {"eye": [0, 0, 5], "view": [0, 0, -1], "fov": 180})"),
              "camera.fov", "must be ≤ 179.9");
  expectError(scene(R"("camera": {"eye": [0, 0, 5], "view": [0, 0, -1], "fov": 0})"), "camera.fov",
              "must be > 0");
}

TEST(SceneErrors, NumbersTooLargeForJsonOrForFloats) {
  expectError(scene(kCamera,
                    R"({"type": "sphere", "center": [0, 1e400, 0], "radius": 1, "material": "m"})"),
              "test.json", "number overflow");
  expectError(
      scene(kCamera, R"({"type": "sphere", "center": [0, 0, 0], "radius": 1e19, "material": "m"})"),
      "objects[0].radius", "at most 1e18");
}

TEST(SceneErrors, CoefficientsAboveOne) {
  expectError(
      scene(
          kCamera,
          R"({"type": "sphere", "center": [0,0,0], "radius": 1, "material": {"transparency": 1.5}})"),
      "objects[0].material.transparency", "must be ≤ 1");
  expectError(
      scene(
          kCamera,
          R"({"type": "sphere", "center": [0,0,0], "radius": 1, "material": {"reflect": [0, 2, 0]}})"),
      "objects[0].material.reflect[1]", "between 0 and 1");
}

TEST(SceneErrors, BadMetaballs) {
  const std::string ball = R"({"center": [0, 0, 0], "radius": 1, "strength": 1})";
  expectError(
      scene(kCamera,
            R"({"type": "metaballs", "threshold": 0, "material": "m", "balls": [)" + ball + "]}"),
      "objects[0].threshold", "must be > 0");
  expectError(
      scene(kCamera, R"({"type": "metaballs", "threshold": 0.5, "material": "m", "balls": []})"),
      "objects[0].balls", "at least one ball");
  expectError(
      scene(
          kCamera,
          R"({"type": "metaballs", "threshold": 0.5, "material": "m", "balls": [{"center": [0,0,0], "radius": 1, "strength": 0}]})"),
      "objects[0].balls[0].strength", "must not be zero");
  expectError(
      scene(
          kCamera,
          R"({"type": "metaballs", "threshold": 0.5, "material": "m", "balls": [{"center": [0,0,0], "radius": -1}]})"),
      "objects[0].balls[0].radius", "must be > 0");
  expectError(
      scene(
          kCamera,
          R"({"type": "metaballs", "threshold": 0.5, "kernel": "gauss", "material": "m", "balls": [)" +
              ball + "]}"),
      "objects[0].kernel", "unknown kernel 'gauss'");
  expectError(
      scene(kCamera,
            R"({"type": "metaballs", "threshold": 2, "material": "m", "balls": [)" + ball + "]}"),
      "objects[0].threshold", "can never reach 2");
}

TEST(SceneErrors, DegenerateTriangle) {
  expectError(
      scene(kCamera,
            R"({"type": "triangle", "vertices": [[0,0,0],[1,1,1],[2,2,2]], "material": "m"})"),
      "objects[0].vertices", "degenerate");
}

TEST(SceneErrors, MissingOrUnreadableMeshFile) {
  expectError(scene(kCamera, R"({"type": "mesh", "file": "no/such/model.obj"})"), "objects[0].file",
              "cannot read mesh");
  expectError(scene(kCamera, R"({"type": "mesh", "file": "scenes"})"), "objects[0].file",
              "a folder with no .obj, .ply, .gltf or .glb files");
  expectError(scene(kCamera, R"({"type": "mesh", "file": "scenes.obj"})"), "objects[0].file",
              "cannot read mesh");
  const auto dir = std::filesystem::temp_directory_path() / "kousen-dir.obj";
  std::filesystem::create_directories(dir);
  expectError(scene(kCamera, R"({"type": "mesh", "file": ")" + dir.string() + R"("})"),
              "objects[0].file", "a folder with no .obj, .ply, .gltf or .glb files");
  const auto bad = std::filesystem::temp_directory_path() / "kousen-bad-index.obj";
  std::ofstream(bad) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\n";
  expectError(scene(kCamera, R"({"type": "mesh", "file": ")" + bad.string() + R"("})"),
              "objects[0].file", "refers to vertex 4, but the file has 3");
  const auto mtl = std::filesystem::temp_directory_path() / "kousen-bad-mtl.mtl";
  std::ofstream(mtl) << "newmtl x\nKd -1 0 0\n";
  const auto withMtl = std::filesystem::temp_directory_path() / "kousen-bad-mtl.obj";
  std::ofstream(withMtl)
      << "mtllib kousen-bad-mtl.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl x\nf 1 2 3\n";
  expectError(scene(kCamera, R"({"type": "mesh", "file": ")" + withMtl.string() + R"("})"),
              "objects[0].file", "material 'x': Kd must be");
}

TEST(SceneErrors, BadInstances) {
  const std::string ball =
      R"("meshes": {"ball": {"file": "scenes/models/lowpoly-sphere-flat.obj"}})";
  expectError(scene(kCamera, R"({"type": "instance", "of": "rock"})", ", " + ball), "objects[0].of",
              "no mesh named 'rock' in \"meshes\" (defined: 'ball')");
  expectError(scene(kCamera, R"({"type": "instance", "of": "rock"})"), "objects[0].of",
              "(defined: none)");
  expectError(scene(kCamera, R"({"type": "instance"})", ", " + ball), "objects[0]",
              "missing required key 'of'");
  expectError(scene(kCamera, kSphere, R"(, "meshes": [1])"), "meshes", "expected an object");
  expectError(scene(kCamera, kSphere, R"(, "meshes": {"b": {"file": "x.obj", "colour": 1}})"),
              "meshes.b", "unknown key 'colour'");
  expectError(scene(kCamera, R"({"type": "instance", "of": "ball", "transform": [{"scale": 0}]})",
                    ", " + ball),
              "objects[0].transform[0].scale", "must not be zero");
}

TEST(SceneErrors, BadConductors) {
  expectError(scene(kCamera, R"({"type": "sphere", "center": [0,0,0], "radius": 1,
                     "material": {"eta": [0.2, 0.4, 1.4]}})"),
              "objects[0].material", "needs both 'eta' and 'k'");
  expectError(scene(kCamera, R"({"type": "sphere", "center": [0,0,0], "radius": 1,
                     "material": {"eta": 1, "k": 3, "reflect": 1}})"),
              "objects[0].material.reflect", "comes from eta and k");
  expectError(scene(kCamera, R"({"type": "sphere", "center": [0,0,0], "radius": 1,
                     "material": {"eta": 0, "k": 3}})"),
              "objects[0].material.eta", "must be > 0");
}

TEST(SceneErrors, BadFilters) {
  expectError(scene(kCamera, kSphere, R"(, "image": {"filter": "lanczos"})"), "image.filter",
              "unknown filter 'lanczos'; available: box, tent, gaussian, mitchell");
  expectError(scene(kCamera, kSphere, R"(, "image": {"filter": {"type": "tent", "radius": 20}})"),
              "image.filter.radius", "must be ≤ 8");
  expectError(scene(kCamera, kSphere, R"(, "image": {"filter": {"radius": 1}})"), "image.filter",
              "missing required key 'type'");
}

TEST(SceneErrors, OutOfRangeSettings) {
  expectError(scene(kCamera, kSphere, R"(, "image": {"spp": 0})"), "image.spp", "between 1 and");
  expectError(scene(kCamera, kSphere, R"(, "image": {"width": 0})"), "image.width",
              "between 1 and");
  expectError(scene(kCamera, kSphere, R"(, "image": {"height": 40000})"), "image.height",
              "40000 is past the limit of 32768; raise it with --limit resolution=N");
  expectError(scene(kCamera, kSphere, R"(, "image": {"spp": 2000000})"), "image.spp",
              "past the limit of 1048576; raise it with --limit spp=N");
  expectError(scene(kCamera, kSphere, R"(, "render": {"max_depth": 1001})"), "render.max_depth",
              "past the limit of 1000; raise it with --limit depth=N");
  expectError(scene(kCamera, kSphere, R"(, "render": {"max_depth": -1})"), "render.max_depth",
              "between 0 and");
  expectError(scene(kCamera, kSphere, R"(, "ambient": [-0.1, 0, 0])"), "ambient[0]", "must be ≥ 0");
}

TEST(SceneErrors, LimitsCanBeRaisedAndLowered) {
  const std::string big = scene(kCamera, kSphere, R"(, "image": {"width": 40000, "spp": 3})");
  Limits limits;
  limits.set("resolution=65536");
  const Scene s = loadSceneFromText(big, "test.json", ".", nullptr, limits);
  EXPECT_EQ(s.settings.width, 40000);
  limits.set("spp=2");
  EXPECT_THROW(loadSceneFromText(big, "test.json", ".", nullptr, limits), InputError);
  limits.set("ray-tree=7");
  EXPECT_EQ(loadSceneFromText(scene(), "test.json", ".", nullptr, limits).settings.rayTreeBudget,
            7);
  auto error = [&](const char* assignment) {
    try {
      limits.set(assignment);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("colours=3").find("unknown limit 'colours'"), std::string::npos);
  for (const char* bad : {"spp", "spp=", "spp=0", "spp=-3", "spp=1e6", "spp=12x", "depth=9999999"})
    EXPECT_NE(error(bad).find("must be an integer from 1 to"), std::string::npos) << bad;
}

TEST(SceneErrors, MessagesArePrintable) {
  // Valid UTF-8 passes; stray bytes, truncated sequences and control characters are escaped.
  EXPECT_EQ(printable("r ≥ 0 'ü'"), "r ≥ 0 'ü'");
  EXPECT_EQ(printable("a\xff\x01"
                      "b\n"),
            "a\\xff\\x01b\\x0a");
  EXPECT_EQ(printable("\xe2\x89"), "\\xe2\\x89");
  EXPECT_EQ(printable("\xc0\xaf"), "\\xc0\\xaf");  // an overlong '/'
}

TEST(SceneErrors, BadTransforms) {
  expectError(
      scene(kCamera, R"({"type": "triangle", "vertices": [[0,0,0],[1,0,0],[0,1,0]], "material": "m",
                                 "transform": [{"scale": 0}]})"),
      "objects[0].transform[0].scale", "must not be zero");
  expectError(
      scene(kCamera, R"({"type": "triangle", "vertices": [[0,0,0],[1,0,0],[0,1,0]], "material": "m",
                                 "transform": [{"shear": 1}]})"),
      "objects[0].transform[0].shear", "unknown key");
  expectError(
      scene(kCamera, R"({"type": "triangle", "vertices": [[0,0,0],[1,0,0],[0,1,0]], "material": "m",
                                 "transform": [{"matrix": [[1,0,0,0],[0,1,0,0],[0,0,0,0],[0,0,0,1]]}]})"),
      "objects[0].transform[0].matrix", "singular");
  expectError(
      scene(kCamera, R"({"type": "triangle", "vertices": [[0,0,0],[1,0,0],[0,1,0]], "material": "m",
                                 "transform": [{"matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0.5,0,1]]}]})"),
      "objects[0].transform[0].matrix[3]", "bottom row");
}

TEST(SceneErrors, MissingSceneFileAndDirectory) {
  EXPECT_THROW(loadScene("/no/such/scene.json", nullptr), InputError);
  try {
    loadScene(KOUSEN_SOURCE_DIR "/scenes", nullptr);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos);
  }
}

TEST(SceneErrors, DevicesAndPipesAreRefused) {
  // /dev/zero would never end; a FIFO with no writer would block forever.
  for (const char* path : {"/dev/zero", "/dev/null"}) {
    try {
      loadScene(path, nullptr);
      ADD_FAILURE() << path;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
    }
  }
}

TEST(SceneErrors, ByteOrderMarkIsAccepted) {
  const auto path = std::filesystem::temp_directory_path() / "kousen-bom-test.json";
  std::ofstream(path) << "\xEF\xBB\xBF" << scene();
  EXPECT_NO_THROW(loadScene(path, nullptr));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace kousen
