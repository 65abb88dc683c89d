// `mpirun -np N kousen render`, on loopback: the image is the one-process image byte for byte,
// checkpoints resume across rank counts, the ranks must read the same scene, and an interrupt
// or a rank's death leaves a whole image or none, and the last checkpoint. Skipped (visibly)
// where mpirun is absent or kousen was built without MPI.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "kousen/image/image_io.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;

// mpirun with as many ranks as asked on this machine's cores (--oversubscribe); as root (CI) it
// must be told that is meant.
std::string mpirun(int ranks) {
  return fmt::format("mpirun --oversubscribe {}-np {} ",
                     ::geteuid() == 0 ? "--allow-run-as-root " : "", ranks);
}

void skipWithoutMpi() {
  if (!KOUSEN_HAVE_MPI) GTEST_SKIP() << "kousen was built without MPI";
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "mpirun is not installed (scripts/setup.sh installs openmpi-bin)";
}

CliRun kousenOnRanks(int ranks, const std::string& args) {
  return runCommand(mpirun(ranks) + KOUSEN_BINARY + " " + args);
}

const std::string kSize = " --width 40 --height 36 --spp 3 --threads 1 -q ";

TEST(Mpi, RanksGiveTheOneProcessImage) {
  skipWithoutMpi();
  for (const std::string scene : {KOUSEN_SOURCE_DIR "/scenes/lecture/08-ray-tree.json",
                                  KOUSEN_SOURCE_DIR "/scenes/cornell-box-path.json"}) {
    SCOPED_TRACE(scene);
    const fs::path one = temp("kousen-mpi-one.pfm"), ranks = temp("kousen-mpi-ranks.pfm");
    ASSERT_EQ(kousen("render " + scene + kSize + "-o " + one.string()).status, 0);
    for (int n : {1, 2, 3, 4}) {
      fs::remove(ranks);
      const CliRun r = kousenOnRanks(n, "render " + scene + kSize + "-o " + ranks.string());
      ASSERT_EQ(r.status, 0) << r.err;
      EXPECT_EQ(readFile(ranks), readFile(one)) << n << " ranks";
    }
  }
  // An AOV, a window and a part go over ranks too.
  const std::string scene = KOUSEN_SOURCE_DIR "/scenes/cornell-box-path.json";
  // And adaptive sampling with its layers and the denoiser (.exr files: the same bytes too).
  for (const std::string extra :
       {"--aov albedo", "--pixels 3,5,37,30",
        "--noise-threshold 0.2 --min-spp 2 --denoise --layers samples,variance,albedo"}) {
    const bool exr = extra.find("--layers") != std::string::npos;
    const fs::path one = temp(exr ? "kousen-mpi-one.exr" : "kousen-mpi-one.pfm");
    const fs::path ranks = temp(exr ? "kousen-mpi-ranks.exr" : "kousen-mpi-ranks.pfm");
    ASSERT_EQ(kousen("render " + scene + kSize + extra + " -o " + one.string()).status, 0);
    const CliRun r = kousenOnRanks(3, "render " + scene + kSize + extra + " -o " + ranks.string());
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(readFile(ranks), readFile(one)) << extra;
  }
}

// A checkpoint made with N ranks resumes with M ranks, or in one process, to the image of a
// render that ran through; and one made in one process resumes over ranks.
TEST(Mpi, CheckpointsResumeAcrossRankCounts) {
  skipWithoutMpi();
  const std::string render = "render " KOUSEN_SOURCE_DIR "/scenes/cornell-box-path.json" +
                             std::string(" --width 40 --height 36 --spp 16 --threads 1 -q ");
  const fs::path full = temp("kousen-mpi-full.pfm"), out = temp("kousen-mpi-resumed.pfm");
  ASSERT_EQ(kousen(render + "-o " + full.string()).status, 0);
  // --time stops after the first pass (one sample): a checkpoint of an unfinished render.
  for (auto [made, resumed] : {std::pair{3, 2}, {2, 0}, {0, 4}}) {
    SCOPED_TRACE(fmt::format("made with {} ranks, resumed with {}", made, resumed));
    const fs::path ckpt = temp("kousen-mpi.ckpt");
    fs::remove(ckpt);
    const std::string first =
        render + "--time 1e-6 --checkpoint " + ckpt.string() + " -o " + out.string();
    const CliRun a = made ? kousenOnRanks(made, first) : kousen(first);
    ASSERT_EQ(a.status, 0) << a.err;
    ASSERT_NE(readFile(out), readFile(full)) << "the first run was to stop early";
    const std::string second = render + "--resume " + ckpt.string() + " -o " + out.string();
    const CliRun b = resumed ? kousenOnRanks(resumed, second) : kousen(second);
    ASSERT_EQ(b.status, 0) << b.err;
    EXPECT_EQ(readFile(out), readFile(full));
  }
}

// --time and --preview-every over ranks: rank 0 stops after the pass past the budget and
// rewrites the output meanwhile; --stats tells the samples taken and what the dealing cost.
TEST(Mpi, TimeBudgetPreviewsAndStats) {
  skipWithoutMpi();
  const fs::path out = temp("kousen-mpi-time.pfm"), stats = temp("kousen-mpi-time.json");
  fs::remove(out);
  const CliRun r =
      kousenOnRanks(2, "render " KOUSEN_SOURCE_DIR
                       "/scenes/cornell-box-path.json --width 64 --height 64 "
                       "--spp 100000 --threads 1 -q --time 0.8 --preview-every 0.1 -o " +
                           out.string() + " --stats " + stats.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(readImage(out).width, 64);
  nlohmann::json s;
  std::ifstream(stats) >> s;
  EXPECT_GT(s["mean_spp"].get<double>(), 1);
  EXPECT_LT(s["mean_spp"].get<double>(), 100000);
  EXPECT_EQ(s["distributed"]["ranks"], 2);
  EXPECT_GT(s["distributed"]["tiles_dealt"].get<int>(), 0);
  EXPECT_GT(s["distributed"]["messages"].get<int>(), 0);
}

// Every rank reads the scene from its own path; a rank whose files differ, or that cannot read
// one, ends the render naming the rank and the file. The ranks here run in folders of their own
// (mpirun's MPMD form, one --wdir each).
TEST(Mpi, RanksMustReadTheSameScene) {
  skipWithoutMpi();
  const fs::path dir = temp("kousen-mpi-scenes");
  for (const char* sub : {"a", "b", "c"}) {
    fs::create_directories(dir / sub);
    std::ofstream(dir / sub / "scene.json")
        << R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
      "lights": [{"type": "point", "position": [0, 0, 5], "intensity": 10}],
      "objects": [{"type": "mesh", "file": "tri.obj", "material": {}}]})";
  }
  auto writeMesh = [&](const char* sub, float z) {
    std::ofstream(dir / sub / "tri.obj") << "v -1 -1 " << z << "\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";
  };
  writeMesh("a", 0), writeMesh("b", 0), writeMesh("c", 0.5f);
  const fs::path out = dir / "out.pfm";
  auto onTwo = [&](const char* other, const std::string& otherOptions = "") {
    const std::string rank =
        fmt::format(" render scene.json --width 16 --height 16 -q -o {}", out.string());
    return runCommand(mpirun(1) + "--wdir " + (dir / "a").string() + " " + KOUSEN_BINARY + rank +
                      " : -np 1 --wdir " + (dir / other).string() + " " + KOUSEN_BINARY + rank +
                      otherOptions);
  };
  const CliRun same = onTwo("b");
  EXPECT_EQ(same.status, 0) << same.err;
  const CliRun differs = onTwo("c");
  EXPECT_EQ(differs.status, 2);
  EXPECT_NE(differs.err.find("rank 1 renders another scene than rank 0: its tri.obj differs"),
            std::string::npos)
      << differs.err;
  const CliRun options = onTwo("b", " --seed 3");
  EXPECT_EQ(options.status, 2);
  EXPECT_NE(options.err.find("rank 1 renders another scene than rank 0: its set of options"),
            std::string::npos)
      << options.err;
  fs::remove(dir / "c" / "tri.obj");
  const CliRun missing = onTwo("c");
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.err.find("rank 1 ("), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("tri.obj: cannot read mesh"), std::string::npos) << missing.err;
}

// Signals to mpirun, or to one rank, as a bash script: the render starts, and once `ready`
// exists (the first checkpoint: the render is under way, however slow the build) and `after`
// more seconds have passed, `action` runs with $pid the mpirun; the result is mpirun's exit
// status and stderr.
CliRun ranksSignalled(int ranks, const std::string& args, const fs::path& ready, double after,
                      const std::string& action) {
  const std::string script = mpirun(ranks) + KOUSEN_BINARY + " " + args +
                             " & pid=$!; while [ ! -f " + ready.string() +
                             " ] && kill -0 $pid 2>/dev/null; do sleep 0.05; done; sleep " +
                             std::to_string(after) + "; " + action + "; wait $pid";
  return runCommand("bash -c '" + script + "'");
}

const std::string kLong = "render " KOUSEN_SOURCE_DIR
                          "/scenes/cornell-box-path.json --width 64 --height 64 --spp 1500 "
                          "-q --checkpoint-every 0.2 ";

// Ctrl-C to mpirun (its SIGINT, which it passes on as SIGTERM): rank 0 writes the samples so far
// and the checkpoint, as one process does; the resume finishes the same image as a render that
// ran through.
TEST(Mpi, InterruptWritesThePartialImageAndResumes) {
  skipWithoutMpi();
  const fs::path out = temp("kousen-mpi-int.pfm"), ckpt = temp("kousen-mpi-int.ckpt"),
                 full = temp("kousen-mpi-int-full.pfm");
  fs::remove(out), fs::remove(ckpt);
  const CliRun r =
      ranksSignalled(3, kLong + "--threads 1 -o " + out.string() + " --checkpoint " + ckpt.string(),
                     ckpt, 0.3, "kill -INT $pid");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("interrupted at"), std::string::npos) << r.err;
  const Image partial = readImage(out);
  EXPECT_EQ(partial.width, 64);
  size_t lit = 0;
  for (const Rgb& p : partial.pixels) lit += maxComponent(p) > 0;
  EXPECT_GT(lit, partial.pixels.size() / 2) << "the partial image holds the finished samples";
  const CliRun resumed =
      kousenOnRanks(2, kLong + "--threads 1 -o " + out.string() + " --resume " + ckpt.string());
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  ASSERT_EQ(kousen(kLong + "--threads 2 -o " + full.string()).status, 0);
  EXPECT_EQ(readFile(out), readFile(full));
}

// A rank killed mid-render: mpirun ends the render naming the rank; there is no truncated
// output, and the last checkpoint resumes.
TEST(Mpi, AKilledRankEndsTheRenderAndKeepsTheCheckpoint) {
  skipWithoutMpi();
  const fs::path out = temp("kousen-mpi-kill.pfm"), ckpt = temp("kousen-mpi-kill.ckpt");
  fs::remove(out), fs::remove(ckpt);
  // Rank 1 is the process whose environment says so.
  const std::string killRankOne =
      "for p in $(pgrep -f kousen-mpi-kill.pfm); do grep -qz OMPI_COMM_WORLD_RANK=1 "
      "/proc/$p/environ 2>/dev/null && kill -9 $p; done";
  const CliRun r =
      ranksSignalled(3, kLong + "--threads 1 -o " + out.string() + " --checkpoint " + ckpt.string(),
                     ckpt, 0.3, killRankOne);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("rank 1"), std::string::npos) << r.err;
  if (fs::exists(out)) {
    EXPECT_EQ(readImage(out).width, 64) << "a whole image or none";
  }
  const CliRun resumed =
      kousen(kLong + "-o " + out.string() + " --resume " + ckpt.string() + " --time 0.2");
  EXPECT_EQ(resumed.status, 0) << resumed.err;
}

}  // namespace
}  // namespace kousen
