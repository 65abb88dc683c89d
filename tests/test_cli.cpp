// The kousen command line, end to end: the real binary, its exit status and its files.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "kousen/image/image_io.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int status;
  std::string err;
};

CliRun kousen(const std::string& args) {
  // ctest runs tests in parallel processes: each call gets a stderr file of its own.
  static int calls = 0;
  const fs::path errFile =
      fs::temp_directory_path() /
      ("kousen-cli-stderr-" + std::to_string(::getpid()) + "-" + std::to_string(calls++) + ".txt");
  const std::string cmd =
      std::string(KOUSEN_BINARY) + " " + args + " 2>" + errFile.string() + " >/dev/null </dev/null";
  const int raw = std::system(cmd.c_str());
  std::ifstream in(errFile);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(errFile);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ss.str()};
}

fs::path temp(const std::string& name) { return fs::temp_directory_path() / name; }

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
    red += p.x == 1;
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
  const fs::path a = temp("kousen-cli-a.pfm"), b = temp("kousen-cli-b.pfm");
  ASSERT_EQ(kousen("render " + kScene + " -q --width 16 --height 8 --max-depth 0 -o " + a.string())
                .status,
            0);
  EXPECT_EQ(readImage(a).width, 16);
  EXPECT_EQ(readImage(a).height, 8);
  ASSERT_EQ(
      kousen("render " + kScene + " -q --width 16 --height 8 --threads 1 -o " + b.string()).status,
      0);
}

}  // namespace
}  // namespace kousen
