// The kousen command line, end to end: the real binary, its exit status and its files.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.h"
#include "kousen/image/image_io.h"
#include "kousen/rays/ray_batch.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;

const std::string kScene = KOUSEN_SOURCE_DIR "/scenes/lecture/01-hitmask.json";

TEST(Cli, VersionAndHelpSucceed) {
  EXPECT_EQ(kousen("--version").status, 0);
  EXPECT_EQ(kousen("render --help").status, 0);
}

TEST(Cli, BadUsageIsStatusTwo) {
  EXPECT_EQ(kousen("").status, 2);
  EXPECT_EQ(kousen("render").status, 2);
  EXPECT_EQ(kousen("render " + kScene + " --spp 0").status, 2);
  EXPECT_EQ(kousen("render " + kScene + " --aov colour").status, 2);
  EXPECT_EQ(kousen("render " + kScene + " --bogus").status, 2);
  const CliRun r = kousen("render " + kScene + " -o " + temp("x.bmp").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown image format"), std::string::npos) << r.err;
}

TEST(Cli, BadSceneIsStatusTwoWithOneMessage) {
  const fs::path bad = temp("kousen-bad.json");
  std::ofstream(bad) << R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]}, "objects": [
    {"type": "sphere", "center": [0,0,0], "radius": -2, "material": {"diffuse": 1}}]})";
  const CliRun r = kousen("render " + bad.string() + " -o " + temp("kousen-bad.png").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("kousen-bad.json: objects[0].radius: must be > 0"), std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(kousen("render /no/such/scene.json").status, 2);
}

TEST(Cli, HitmaskAovIsRedAndBlack) {
  const fs::path out = temp("kousen-cli-mask.png");
  const CliRun r = kousen("render " + kScene + " --aov hitmask --width 32 --height 24 --quiet -o " +
                          out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "--quiet printed: " << r.err;
  const Image img = readImage(out);
  EXPECT_EQ(img.width, 32);
  EXPECT_EQ(img.height, 24);
  int red = 0;
  for (const Rgb& p : img.pixels) {
    ASSERT_TRUE(p == Rgb(1, 0, 0) || p == Rgb(0.0f));
    red += p.r == 1;
  }
  EXPECT_GT(red, 0);
  EXPECT_LT(red, 32 * 24);
}

TEST(Cli, StatsJsonAndSummaryLine) {
  const fs::path out = temp("kousen-cli.exr"), stats = temp("kousen-cli-stats.json");
  const CliRun r = kousen(
      "render " + std::string(KOUSEN_SOURCE_DIR) +
      "/scenes/lecture/08-ray-tree.json --width 40 --height 30 --spp 2 --threads 2 --seed 3 -o " +
      out.string() + " --stats " + stats.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("Mrays/s"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(std::ifstream(stats));
  EXPECT_EQ(j["width"], 40);
  EXPECT_EQ(j["height"], 30);
  EXPECT_EQ(j["spp"], 2);
  EXPECT_EQ(j["threads"], 2);
  EXPECT_EQ(j["rays"]["camera"], 40 * 30 * 2);
  EXPECT_GT(j["rays"]["shadow"], 0);
  EXPECT_GT(j["rays"]["reflection"], 0);
  EXPECT_GT(j["rays"]["refraction"], 0);
  EXPECT_GT(j["wall_s"], 0.0);
  EXPECT_EQ(readImage(out).width, 40);
}

TEST(Cli, CommandLineOverridesTheScene) {
  const std::string scene = std::string(KOUSEN_SOURCE_DIR) + "/scenes/lecture/05-reflection.json";
  auto run = [&](const std::string& args) {
    const fs::path img = temp("kousen-cli-override.pfm"), stats = temp("kousen-cli-override.json");
    const CliRun r = kousen("render " + scene + " -q --width 16 --height 8 " + args + " -o " +
                            img.string() + " --stats " + stats.string());
    EXPECT_EQ(r.status, 0) << r.err;
    return std::pair{readImage(img), nlohmann::json::parse(std::ifstream(stats))};
  };
  const auto [base, baseStats] = run("--spp 2 --seed 1");
  EXPECT_EQ(base.width, 16);
  EXPECT_EQ(base.height, 8);
  EXPECT_EQ(baseStats["spp"], 2);
  EXPECT_EQ(baseStats["rays"]["camera"], 16 * 8 * 2);
  EXPECT_GT(baseStats["rays"]["reflection"], 0);
  const auto [flat, flatStats] = run("--spp 2 --seed 1 --max-depth 0");
  EXPECT_EQ(flatStats["rays"]["reflection"], 0);  // the mirror is not followed
  EXPECT_FALSE(flat.pixels == base.pixels);
  const auto [reseeded, reseededStats] = run("--spp 2 --seed 2");
  EXPECT_EQ(reseededStats["seed"], 2);
  EXPECT_FALSE(reseeded.pixels == base.pixels);  // other jitter
  const auto [again, againStats] = run("--spp 2 --seed 1 --threads 1");
  EXPECT_TRUE(again.pixels == base.pixels);  // same seed, any thread count: same image
}

// -D sets any scene value by its JSON path, in every format, and a Mitsuba scene's $parameters;
// the render is the one of the edited file. A path that leads nowhere is exit 2 naming it.
TEST(Cli, OverridesSetSceneValuesByTheirPath) {
  const std::string dir = KOUSEN_SOURCE_DIR "/scenes/";
  const std::string small = " --width 24 --height 18 -q -o ";
  const fs::path a = temp("kousen-set-a.pfm"), b = temp("kousen-set-b.pfm");
  auto same = [&](const std::string& first, const std::string& second) {
    const CliRun r1 = kousen(first + small + a.string()), r2 = kousen(second + small + b.string());
    ASSERT_EQ(r1.status, 0) << r1.err;
    ASSERT_EQ(r2.status, 0) << r2.err;
    EXPECT_EQ(readFile(a), readFile(b)) << first << " | " << second;
  };
  // The edited file.
  nlohmann::json edited;
  std::ifstream(dir + "lecture/08-ray-tree.json") >> edited;
  edited["camera"]["fov"] = 30;
  edited["objects"][1]["material"] = "mirror";
  const fs::path file = temp("kousen-set-edited.json");
  std::ofstream(file) << edited.dump();
  same(
      "render " + dir + "lecture/08-ray-tree.json -D camera.fov=30 -D 'objects[1].material=mirror'",
      "render " + file.string());
  same("render " + dir + "lecture/08-ray-tree.json -D image.spp=2",
       "render " + dir + "lecture/08-ray-tree.json --spp 2");
  same("render " + dir + "pbrt/spheres.pbrt -D image.spp=2",
       "render " + dir + "pbrt/spheres.pbrt --spp 2");
  same("render " + dir + "mitsuba/spheres.xml -D spp=2",
       "render " + dir + "mitsuba/spheres.xml --spp 2");
  auto refused = [&](const std::string& args, const std::string& why) {
    const CliRun r = kousen("render " + args + small + a.string());
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
  };
  refused(dir + "lecture/08-ray-tree.json -D camera.fvo=30",
          "unknown key 'fvo' (did you mean 'fov'?)");
  refused(dir + "lecture/08-ray-tree.json -D 'objects[99].radius=1'",
          "-D objects[99].radius: 'objects' has");
  refused(dir + "lecture/08-ray-tree.json -D fov", "-D fov: expected PATH=VALUE");
  refused(dir + "mitsuba/spheres.xml -D spq=2",
          "-D spq: unknown parameter 'spq' (did you mean 'spp'?)");
  // Other -D values are another scene to a checkpoint.
  const fs::path ckpt = temp("kousen-set.ckpt");
  const std::string scene = "render " + dir + "lecture/08-ray-tree.json";
  ASSERT_EQ(
      kousen(scene + " -D camera.fov=30 --checkpoint " + ckpt.string() + small + a.string()).status,
      0);
  EXPECT_EQ(
      kousen(scene + " -D camera.fov=30 --resume " + ckpt.string() + small + a.string()).status, 0);
  EXPECT_EQ(
      kousen(scene + " -D camera.fov=31 --resume " + ckpt.string() + small + a.string()).status, 2);
}

TEST(Cli, ExponentialRayTreeIsCutAndReported) {
  // Glass that also mirrors perfectly, inside a mirror ball, depth 1000, no weight cutoff:
  // 2^1000 branches unless the per-camera-ray budget stops it.
  const fs::path scene = temp("kousen-cli-tree.json"), stats = temp("kousen-cli-tree-stats.json");
  std::ofstream(scene)
      << R"({"camera": {"eye": [0,0,5], "look_at": [0,0,0]}, "image": {"width": 4, "height": 4},
    "render": {"max_depth": 1000, "min_weight": 0}, "background": 1,
    "objects": [{"type": "sphere", "center": [0,0,0], "radius": 1, "material": {"diffuse": 0, "reflect": 1, "transmit": 1, "ior": 1.5}},
                {"type": "sphere", "center": [0,0,0], "radius": 10, "material": {"diffuse": 0, "reflect": 1}}]})";
  const CliRun r = kousen("render " + scene.string() + " -o " +
                          temp("kousen-cli-tree.pfm").string() + " --stats " + stats.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("ray-tree budget"), std::string::npos) << r.err;
  EXPECT_GT(nlohmann::json::parse(std::ifstream(stats))["truncated_ray_trees"], 0);
  // The budget is a limit like the others: lowered, the message names the new value.
  const CliRun low = kousen("render " + scene.string() + " --limit ray-tree=3 -o " +
                            temp("kousen-cli-tree.pfm").string());
  ASSERT_EQ(low.status, 0) << low.err;
  EXPECT_NE(low.err.find("ray-tree budget of 3 branches"), std::string::npos) << low.err;
}

TEST(Cli, CommandLineSettingsObeyTheLimits) {
  const CliRun over = kousen("render " + kScene + " --spp 2000000 -o " + temp("x.png").string());
  EXPECT_EQ(over.status, 2);
  EXPECT_NE(
      over.err.find("--spp 2000000 is past the limit of 1048576; raise it with --limit spp=N"),
      std::string::npos)
      << over.err;
  EXPECT_EQ(kousen("render " + kScene + " --limit spp=2 --spp 3 -o x.png").status, 2);
  EXPECT_EQ(kousen("render " + kScene + " --limit bogus=2").status, 2);
  // Repeatable, and the option does not swallow the scene after it.
  const CliRun ok =
      kousen("render --limit spp=2 --limit resolution=64 " + kScene +
             " --spp 2 --width 8 --height 8 --quiet -o " + temp("kousen-cli-limits.png").string());
  EXPECT_EQ(ok.status, 0) << ok.err;
  // --width replaces the scene's width, but its height (240) still counts.
  const CliRun side = kousen("render --limit resolution=64 " + kScene + " --width 8 -o x.png");
  EXPECT_EQ(side.status, 2);
  EXPECT_NE(side.err.find("a 8x240 render is past the limit of 64"), std::string::npos) << side.err;
}

TEST(Cli, RaysAndTraceSpeakTheRaysFormat) {
  const std::string mesh = std::string(KOUSEN_SOURCE_DIR) + "/scenes/models/cornell_box.obj";
  const fs::path rays = temp("kousen-cli.rays"), hits = temp("kousen-cli.hits");
  ASSERT_EQ(kousen("rays " + mesh + " --kind primary -n 1000 -o " + rays.string()).status, 0);
  EXPECT_EQ(fs::file_size(rays), 16u + 1000 * 32);
  const CliRun r = kousen("trace " + mesh + " " + rays.string() +
                          " --reps 3 --build-reps 3 --threads 2 -o " + hits.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"build_ms", "build_first_ms", "rays", "reps", "median_s", "mrays_per_s",
                          "hits", "bvh_bytes", "sah_cost"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_GE(j["sah_cost"], 2.0);  // the root node and at least one packet
  EXPECT_EQ(j["rays"], 1000);
  EXPECT_EQ(j["reps"], 3);
  EXPECT_EQ(j["build_reps"], 3);
  EXPECT_GT(j["hits"], 300);  // the box fills much of the camera's view
  EXPECT_EQ(fs::file_size(hits), 16u + 1000 * 16);
  // The same rays as occlusion queries (their tmax is +inf): occluded exactly where a closest
  // hit was found, written as rays.md says (t = 0, prim 0xFFFFFFFE, u = v = 0).
  const fs::path occluded = temp("kousen-cli-occluded.hits");
  const CliRun o =
      kousen("trace " + mesh + " " + rays.string() + " --occluded -o " + occluded.string());
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(nlohmann::json::parse(o.out)["hits"], j["hits"]);
  const std::vector<HitRecord> closest = readHits(hits), answers = readHits(occluded);
  ASSERT_EQ(answers.size(), closest.size());
  for (size_t i = 0; i < answers.size(); ++i) {
    const HitRecord& a = answers[i];
    if (closest[i].prim == kMissPrim) {
      EXPECT_TRUE(a.prim == kMissPrim && std::isinf(a.t) && a.u == 0 && a.v == 0) << "ray " << i;
    } else {
      EXPECT_TRUE(a.prim == kOccludedPrim && a.t == 0 && a.u == 0 && a.v == 0) << "ray " << i;
    }
  }
  EXPECT_EQ(kousen("trace " + mesh + " " + mesh).status, 2);  // not a rays file
  EXPECT_EQ(kousen("trace /no/such.obj " + rays.string()).status, 2);
}

// A pbrt-v4 or Mitsuba 3 scene renders directly, and `kousen convert` writes a Kousen scene
// (elsewhere: its file paths re-anchored) that renders the same image bit for bit.
void expectConvertsToTheSameImage(const std::string& scene, const std::string& name) {
  SCOPED_TRACE(scene);
  fs::create_directories(temp("kousen-converted"));
  const fs::path json = temp("kousen-converted") / (name + ".json");
  const CliRun converted = kousen("convert " + scene + " " + json.string());
  ASSERT_EQ(converted.status, 0) << converted.err;
  const std::string settings = " --width 24 --height 16 --spp 2 --threads 2 -q -o ";
  const fs::path a = temp("kousen-" + name + "-direct.pfm"),
                 b = temp("kousen-" + name + "-converted.pfm");
  const CliRun direct = kousen("render " + scene + settings + a.string());
  ASSERT_EQ(direct.status, 0) << direct.err;
  const CliRun viaJson = kousen("render " + json.string() + settings + b.string());
  ASSERT_EQ(viaJson.status, 0) << viaJson.err;
  EXPECT_TRUE(readImage(a).pixels == readImage(b).pixels);
}

TEST(Cli, ImportedScenesRenderAndConvertToTheSameImage) {
  expectConvertsToTheSameImage(KOUSEN_SOURCE_DIR "/scenes/pbrt/spheres.pbrt", "pbrt-spheres");
  expectConvertsToTheSameImage(KOUSEN_SOURCE_DIR "/scenes/mitsuba/spheres.xml", "mitsuba-spheres");
  // The analytic shapes, instanced ones, a spot light and an area light, from both formats.
  const fs::path pbrt = temp("kousen-quadrics.pbrt");
  std::ofstream(pbrt) << R"(LookAt 0 -6 2  0 0 0  0 0 1
    Camera "perspective" "float fov" [ 50 ]
    Integrator "path" "integer maxdepth" [ 3 ]
    WorldBegin
    LightSource "spot" "point3 from" [ 0 -3 4 ] "point3 to" [ 0 0 0 ] "float coneangle" [ 40 ]
    AttributeBegin
      AreaLightSource "diffuse" "rgb L" [ 4 4 3 ]
      Translate 0 0 3
      ReverseOrientation
      Shape "disk" "float radius" [ 1 ] "float innerradius" [ 0.3 ]
    AttributeEnd
    ObjectBegin "post"
      Shape "cylinder" "float radius" [ 0.3 ] "float zmin" [ -1 ] "float zmax" [ 1 ] "float phimax" [ 300 ]
    ObjectEnd
    AttributeBegin
      Translate -1.5 0 0
      ObjectInstance "post"
    AttributeEnd
    Shape "disk" "float height" [ -1 ] "float radius" [ 5 ]
)";
  expectConvertsToTheSameImage(pbrt.string(), "pbrt-quadrics");
  const fs::path xml = temp("kousen-quadrics.xml");
  std::ofstream(xml) << R"(<scene version="3.0.0">
  <sensor type="perspective"><float name="fov" value="45"/>
    <transform name="to_world"><lookat origin="0, 2, 6" target="0, 0, 0" up="0, 1, 0"/></transform>
  </sensor>
  <shape type="cube"><transform name="to_world"><scale value="0.5"/><rotate y="1" angle="30"/></transform>
    <bsdf type="roughconductor"><string name="material" value="Au"/></bsdf></shape>
  <shape type="cylinder"><point name="p0" value="1.5, -1, 0"/><point name="p1" value="1.5, 1, 0"/>
    <float name="radius" value="0.3"/></shape>
  <shape type="disk"><transform name="to_world"><rotate x="1" angle="90"/><translate y="2"/></transform>
    <emitter type="area"><rgb name="radiance" value="5"/></emitter></shape>
</scene>
)";
  expectConvertsToTheSameImage(xml.string(), "mitsuba-quadrics");
  // A pbrt file that names a missing mesh: status 2, the file and line named.
  const fs::path bad = temp("kousen-missing-mesh.pbrt");
  std::ofstream(bad) << "WorldBegin\nShape \"plymesh\" \"string filename\" \"nowhere.ply\"\n";
  const CliRun r = kousen("render " + bad.string() + " -q -o " + temp("kousen-never.png").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("kousen-missing-mesh.pbrt:2: plymesh: cannot read"), std::string::npos)
      << r.err;
}

// The same with a real pbrt-v4 scene and its PLY meshes, from ../shared.
TEST(Cli, ImportedSharedSceneRendersAndConvertsToTheSameImage) {
  const fs::path scene = KOUSEN_SOURCE_DIR "/../shared/data/bitterli/veach-mis/scene-v4.pbrt";
  if (!fs::is_regular_file(scene)) GTEST_SKIP() << "../shared/data is not present";
  expectConvertsToTheSameImage(scene.string(), "veach-mis");
}

TEST(Cli, MemoryLimitRefusesBeforeAllocating) {
  const CliRun film =
      kousen("render " + kScene + " --width 20000 --height 20000 --max-memory 1G -o " +
             temp("kousen-mem.png").string());
  EXPECT_EQ(film.status, 2);
  EXPECT_NE(film.err.find("more than the memory limit of 1024 MiB"), std::string::npos) << film.err;
  const CliRun mesh =
      kousen("render " + std::string(KOUSEN_SOURCE_DIR) +
             "/scenes/showcase.json --max-memory 4K -o " + temp("kousen-mem.png").string());
  EXPECT_EQ(mesh.status, 2);
  EXPECT_NE(mesh.err.find("objects[0].file: loading the meshes"), std::string::npos) << mesh.err;
  EXPECT_EQ(kousen("render " + kScene + " --max-memory lots").status, 2);
  EXPECT_EQ(kousen("render " + kScene + " -q --width 8 --height 8 --max-memory 64M -o " +
                   temp("kousen-mem.png").string())
                .status,
            0);
}

// A real render process, signalled: it must stop promptly, save every finished sample, and a
// resume from its checkpoint must give the uninterrupted image bit for bit.
struct Signalled {
  int status;
  std::string err;
};

Signalled renderAndSignal(const std::string& args, const char* signals, double after) {
  const fs::path err = temp("kousen-signal-" + std::to_string(::getpid()) + ".txt");
  const fs::path status = err.string() + ".status";
  const std::string script = "( " + std::string(KOUSEN_BINARY) + " " + args + " 2>" + err.string() +
                             " & pid=$!; sleep " + std::to_string(after) + "; for s in " + signals +
                             "; do kill -$s $pid; done; wait $pid; echo $? > " + status.string() +
                             " )";
  EXPECT_EQ(std::system(("bash -c '" + script + "'").c_str()), 0);
  std::stringstream e, st;
  e << std::ifstream(err).rdbuf();
  st << std::ifstream(status).rdbuf();
  return {std::stoi(st.str()), e.str()};
}

const std::string kSlow =
    " " KOUSEN_SOURCE_DIR "/scenes/showcase.json --width 96 --height 96 --spp 200 -q ";

TEST(Signals, InterruptSavesTheSamplesSoFarAndResumeFinishesBitForBit) {
  const fs::path partial = temp("kousen-sig-partial.pfm"), ckpt = temp("kousen-sig.ckpt");
  const fs::path resumed = temp("kousen-sig-resumed.pfm"), full = temp("kousen-sig-full.pfm");
  fs::remove(ckpt);
  const auto start = std::chrono::steady_clock::now();
  const Signalled r = renderAndSignal(
      "render" + kSlow + "--threads 1 -o " + partial.string() + " --checkpoint " + ckpt.string(),
      "INT", 0.4);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.status, 130) << r.err;  // 128 + SIGINT: it was still running, and stopped
  EXPECT_LT(seconds, 0.4 + 1.5) << "took too long to stop";
  EXPECT_NE(r.err.find("interrupted at"), std::string::npos) << r.err;
  const Image part = readImage(partial);
  size_t lit = 0;
  for (const Rgb& p : part.pixels) lit += maxComponent(p) > 0;
  EXPECT_GT(lit, part.pixels.size() / 2) << "the partial image holds the finished samples";

  ASSERT_EQ(
      kousen("render" + kSlow + "--threads 2 -o " + resumed.string() + " --resume " + ckpt.string())
          .status,
      0);
  ASSERT_EQ(kousen("render" + kSlow + "--threads 2 -o " + full.string()).status, 0);
  const Image a = readImage(resumed), b = readImage(full);
  EXPECT_TRUE(a.pixels == b.pixels) << "resumed render differs from the uninterrupted one";
  EXPECT_FALSE(part.pixels == b.pixels);

  // A checkpoint refuses another scene or other settings.
  const CliRun other =
      kousen("render" + kSlow + "--seed 5 -o " + resumed.string() + " --resume " + ckpt.string());
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("another scene or other settings"), std::string::npos) << other.err;

  // And one made by a version of Kousen whose sample sequence differs (format C1).
  {
    std::fstream f(ckpt, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(7);
    f.put('1');
  }
  const CliRun old =
      kousen("render" + kSlow + "-o " + resumed.string() + " --resume " + ckpt.string());
  EXPECT_EQ(old.status, 2);
  EXPECT_NE(old.err.find("another version of Kousen"), std::string::npos) << old.err;
}

// A checkpoint belongs to the scene's files as they were: after an edit of a mesh the scene
// names (not of the scene file), resuming is refused; with the files unchanged it is allowed.
TEST(Checkpoints, EveryFileTheSceneReadIsPartOfTheFingerprint) {
  const fs::path dir = temp("kousen-fingerprint");
  fs::create_directories(dir);
  const fs::path mesh = dir / "tri.obj", scene = dir / "scene.json", ckpt = dir / "c.ckpt",
                 out = dir / "out.pfm";
  auto writeMesh = [&](float z) {
    std::ofstream(mesh) << "v -1 -1 " << z << "\nv 1 -1 " << z << "\nv 0 1 " << z << "\nf 1 2 3\n";
  };
  writeMesh(0);
  std::ofstream(scene) << R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
    "lights": [{"type": "point", "position": [0, 0, 5], "intensity": 10}],
    "objects": [{"type": "mesh", "file": "tri.obj", "material": {}}]})";
  const std::string render =
      "render " + scene.string() + " --width 8 --height 8 --spp 2 -q -o " + out.string();
  ASSERT_EQ(kousen(render + " --checkpoint " + ckpt.string()).status, 0);
  EXPECT_EQ(kousen(render + " --resume " + ckpt.string()).status, 0) << "unchanged files";
  writeMesh(0.5f);
  const CliRun edited = kousen(render + " --resume " + ckpt.string());
  EXPECT_EQ(edited.status, 2);
  EXPECT_NE(edited.err.find("another scene or other settings"), std::string::npos) << edited.err;
}

// A render split into N parts (kousen render --part I/N) and merged is the one-process image,
// byte for byte, for both integrators and any N; merge refuses parts that are missing,
// duplicated or of another render (another seed, or a mesh edited in between).
TEST(Parts, MergedPartsAreTheOneProcessImage) {
  const std::string size = " --width 40 --height 36 --spp 2 --threads 2 -q ";
  for (const std::string scene : {KOUSEN_SOURCE_DIR "/scenes/lecture/08-ray-tree.json",
                                  KOUSEN_SOURCE_DIR "/scenes/cornell-box-path.json"}) {
    SCOPED_TRACE(scene);
    const fs::path full = temp("kousen-parts-full.pfm"), merged = temp("kousen-parts-merged.pfm");
    ASSERT_EQ(kousen("render " + scene + size + "-o " + full.string()).status, 0);
    for (int n : {1, 2, 3, 5, 8}) {
      std::string parts;
      for (int i = 1; i <= n; ++i) {
        const fs::path part = temp(fmt::format("kousen-part-{}-of-{}.kpart", i, n));
        const CliRun r =
            kousen(fmt::format("render {}{}--part {}/{} -o {}", scene, size, i, n, part.string()));
        ASSERT_EQ(r.status, 0) << r.err;
        parts += fmt::format(" {}", part.string());
      }
      const CliRun m = kousen("merge" + parts + " -o " + merged.string());
      ASSERT_EQ(m.status, 0) << m.err;
      EXPECT_EQ(readFile(merged), readFile(full)) << n << " parts";
    }
  }
}

// One render writes the image and its layers into one EXR; kousen denoise reads it back and gives
// what --denoise gives; adaptive parts merge to the one-process image, layers and all.
TEST(Layers, MultiLayerExrDenoiseAndAdaptiveSamplingFromTheCommandLine) {
  const std::string scene = KOUSEN_SOURCE_DIR "/scenes/cornell-box-path.json";
  const std::string size = " --width 48 --height 40 --spp 16 --threads 2 -q ";
  const fs::path layered = temp("kousen-layers.exr"), denoised = temp("kousen-denoised.exr");
  const fs::path again = temp("kousen-denoised-again.exr"), plain = temp("kousen-plain.exr");
  ASSERT_EQ(kousen("render " + scene + size + "-o " + plain.string()).status, 0);
  CliRun r = kousen("render " + scene + size + "--layers albedo,normal,depth,variance,samples -o " +
                    layered.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const LayeredImage image = readLayeredExr(layered);
  EXPECT_EQ(image.channels.size(), 14u);
  EXPECT_TRUE(image.rgb("", layered).pixels == readImage(plain).pixels);  // the same beauty
  r = kousen("render " + scene + size + "--denoise -o " + denoised.string());
  ASSERT_EQ(r.status, 0) << r.err;
  r = kousen("denoise " + layered.string() + " --threads 1 -o " + again.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(readImage(again).pixels == readImage(denoised).pixels);
  EXPECT_FALSE(readImage(again).pixels == readImage(plain).pixels);
  EXPECT_EQ(readLayeredExr(again).channels.size(), 14u);  // the other layers kept

  // Refusals name the problem.
  auto refused = [&](const std::string& args, const std::string& message) {
    const CliRun bad = kousen(args);
    EXPECT_EQ(bad.status, 2) << args;
    EXPECT_NE(bad.err.find(message), std::string::npos) << bad.err;
  };
  refused("render " + scene + size + "--layers albedo -o " + temp("x.png").string(),
          "name the output .exr");
  refused("render " + scene + size + "--layers bogus -o " + layered.string(), "bogus");
  refused("render " + scene + size + "--aov depth --denoise -o " + layered.string(),
          "renders data, not colour");
  refused("render " + scene + size + "--noise-threshold 0.1 --min-spp 32 -o " + layered.string(),
          "--min-spp 32 is more than --spp 16");
  refused("denoise " + plain.string() + " -o " + again.string(), "has no channel variance.R");
  refused("render " + scene + size + "--noise-threshold nan -o " + layered.string(),
          "--noise-threshold nan");
  refused("render " + scene + size + "--min-spp 8 -o " + layered.string(),
          "give --noise-threshold too");

  // A denoised window is the window denoised alone: no black from the unrendered pixels around
  // it bleeds into its border.
  const fs::path full = temp("kousen-denoised-full.pfm"), window = temp("kousen-denoised-win.pfm");
  ASSERT_EQ(kousen("render " + scene + size + "--denoise -o " + full.string()).status, 0);
  ASSERT_EQ(kousen("render " + scene + size + "--denoise --pixels 8,8,40,32 -o " + window.string())
                .status,
            0);
  const Image cropped = readImage(full).cropped(8, 8, 40, 32), alone = readImage(window);
  ASSERT_EQ(alone.width, 32);
  double sumCropped = 0, sumAlone = 0;
  for (int y = 0; y < 24; ++y)
    for (int x : {0, 31})
      sumCropped += luminance(cropped.at(x, y)), sumAlone += luminance(alone.at(x, y));
  EXPECT_NEAR(sumAlone, sumCropped, 0.1 * sumCropped);

  // Adaptive sampling: the stats say how the samples spread; parts merge bit for bit, into the
  // very layers one process writes.
  const std::string adaptive =
      " --width 40 --height 36 --spp 64 --threads 2 -q "
      "--noise-threshold 0.05 --min-spp 8 --layers samples,variance ";
  const fs::path whole = temp("kousen-adaptive.exr"), stats = temp("kousen-adaptive.json");
  r = kousen("render " + scene + adaptive + "--stats " + stats.string() + " -o " + whole.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(readFile(stats));
  EXPECT_LT(s["mean_spp"].get<double>(), 64);
  EXPECT_EQ(s["samples_per_pixel"]["min"].get<int>(), 8);
  EXPECT_EQ(s["samples_per_pixel"]["max"].get<int>(), 64);
  EXPECT_EQ(s["adaptive"]["min_spp"].get<int>(), 8);
  std::string parts;
  for (int i = 1; i <= 3; ++i) {
    const fs::path part = temp(fmt::format("kousen-adaptive-{}.kpart", i));
    r = kousen(fmt::format("render {}{}--part {}/3 -o {}", scene, adaptive, i, part.string()));
    ASSERT_EQ(r.status, 0) << r.err;
    parts += " " + part.string();
  }
  const fs::path merged = temp("kousen-adaptive-merged.exr");
  r = kousen("merge" + parts + " -o " + merged.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const LayeredImage a = readLayeredExr(whole), b = readLayeredExr(merged);
  ASSERT_EQ(a.channels.size(), 7u);
  EXPECT_EQ(b.channels.size(), a.channels.size());
  for (const char* name : {"R", "G", "B", "samples", "variance.G"})
    EXPECT_TRUE(*a.find(name) == *b.find(name)) << name;
  refused("merge" + parts + " -o " + temp("x.png").string(), "name the output .exr");
}

// --pixels renders a window alone (pbrt's pixel bounds): the same pixels, bit for bit, as that
// region of the whole render.
TEST(Parts, APixelWindowIsThatRegionOfTheFullRender) {
  const std::string scene = KOUSEN_SOURCE_DIR "/scenes/cornell-box-path.json";
  const std::string size = " --width 40 --height 36 --spp 2 --threads 2 -q ";
  const fs::path full = temp("kousen-window-full.pfm"), window = temp("kousen-window.pfm");
  ASSERT_EQ(kousen("render " + scene + size + "-o " + full.string()).status, 0);
  const CliRun r = kousen("render " + scene + size + "--pixels 5,7,33,30 -o " + window.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const Image w = readImage(window);
  EXPECT_EQ(w.width, 28);
  EXPECT_EQ(w.height, 23);
  EXPECT_TRUE(w.pixels == readImage(full).cropped(5, 7, 33, 30).pixels);
  for (const char* bad : {"0,0,41,10", "5,5,5,10", "1,2,3", "-1,0,4,4", "0,0,4,4,"})
    EXPECT_EQ(
        kousen("render " + scene + size + "--pixels " + bad + " -o " + window.string()).status, 2)
        << bad;
}

TEST(Parts, MergeRefusesPartsThatDoNotMakeOneRender) {
  const fs::path dir = temp("kousen-parts-bad");
  fs::create_directories(dir);
  const fs::path mesh = dir / "tri.obj", scene = dir / "scene.json";
  auto writeMesh = [&](float z) {
    std::ofstream(mesh) << "v -1 -1 " << z << "\nv 1 -1 " << z << "\nv 0 1 " << z << "\nf 1 2 3\n";
  };
  writeMesh(0);
  std::ofstream(scene) << R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
    "lights": [{"type": "point", "position": [0, 0, 5], "intensity": 10}],
    "objects": [{"type": "mesh", "file": "tri.obj", "material": {}}]})";
  auto part = [&](int i, const std::string& extra = "") {
    const fs::path out = dir / fmt::format("p{}{}.kpart", i, extra.empty() ? "" : "x");
    const CliRun r = kousen(fmt::format("render {} --width 40 --height 20 -q --part {}/3 {} -o {}",
                                        scene.string(), i, extra, out.string()));
    EXPECT_EQ(r.status, 0) << r.err;
    return fmt::format(" {}", out.string());
  };
  const std::string p1 = part(1), p2 = part(2), p3 = part(3);
  const std::string out = " -o " + (dir / "out.pfm").string();
  EXPECT_EQ(kousen("merge" + p1 + p2 + p3 + out).status, 0);
  auto refused = [&](const std::string& parts, const std::string& why) {
    const CliRun r = kousen("merge" + parts + out);
    EXPECT_EQ(r.status, 2) << parts;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
  };
  refused(p1 + p3, "part 2 of 3 is missing");
  refused(p1, "parts 2, 3 of 3 are missing");
  refused(p1 + p1 + p2 + p3, "are both part 1 of 3");
  refused(p1 + part(2, "--seed 9") + p3, "belongs to another render");
  writeMesh(0.5f);
  refused(p1 + part(2, "-q") + p3, "belongs to another render");  // the same options, another mesh
  refused(fmt::format(" {}", scene.string()), "not a Kousen part");
  // A part goes to a .kpart, and only a part does; I/N must be a part of N.
  EXPECT_EQ(
      kousen("render " + scene.string() + " -q --part 1/3 -o " + (dir / "x.png").string()).status,
      2);
  EXPECT_EQ(kousen("render " + scene.string() + " -q -o " + (dir / "x.kpart").string()).status, 2);
  for (const char* bad : {"0/3", "4/3", "1/0", "2", "1/2x"})
    EXPECT_EQ(kousen("render " + scene.string() + " -q --part " + bad + " -o " +
                     (dir / "x.kpart").string())
                  .status,
              2)
        << bad;
}

TEST(Signals, TermStopsLikeIntAndASecondInterruptQuitsAtOnce) {
  const fs::path out = temp("kousen-sig-term.pfm");
  EXPECT_EQ(
      renderAndSignal("render" + kSlow + "--threads 1 -o " + out.string(), "TERM", 0.3).status,
      143);
  EXPECT_TRUE(fs::exists(out));
  EXPECT_EQ(
      renderAndSignal("render" + kSlow + "--threads 1 -o " + out.string(), "INT INT", 0.3).status,
      130);
}

// --time renders passes until the time is used; --preview-every rewrites the output meanwhile.
TEST(Progressive, TimeBudgetAndPreviews) {
  const fs::path out = temp("kousen-progressive.pfm"), mid = temp("kousen-progressive-mid.pfm"),
                 stats = temp("kousen-progressive.json");
  fs::remove(out);
  fs::remove(mid);
  const std::string script =
      "( " + std::string(KOUSEN_BINARY) + " render " + KOUSEN_SOURCE_DIR +
      "/scenes/cornell-box-path.json --width 32 --height 32 --time 1.5 --preview-every 0.2 -q -o " +
      out.string() + " --stats " + stats.string() + " & pid=$!; sleep 0.9; cp " + out.string() +
      " " + mid.string() + "; wait $pid )";
  ASSERT_EQ(std::system(("bash -c '" + script + "'").c_str()), 0);
  ASSERT_TRUE(fs::exists(mid)) << "no preview was written during the render";
  const Image preview = readImage(mid), final = readImage(out);
  EXPECT_EQ(preview.width, 32);
  EXPECT_FALSE(preview.pixels == final.pixels) << "the final image has more samples";
  const auto j = nlohmann::json::parse(std::ifstream(stats));
  EXPECT_GE(j["wall_s"].get<double>(), 1.5);
  EXPECT_LT(j["wall_s"].get<double>(), 5.0);
  EXPECT_GT(j["mean_spp"].get<double>(), 1.0);
  EXPECT_LT(j["mean_spp"].get<double>(), j["spp"].get<double>());
}

}  // namespace
}  // namespace kousen
