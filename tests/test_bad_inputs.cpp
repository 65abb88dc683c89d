// The bad-input corpus (tests/bad-inputs/) through the real binary: every file gives exit
// status 2 and one line naming the file and the problem, within a time and memory bound; never
// a crash or a hang. Plus the cases a repository cannot hold: missing and unreadable files,
// folders and pipes where files belong, and JSON nested deeper than any stack.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace kousen {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(KOUSEN_SOURCE_DIR) / "tests/bad-inputs";
constexpr unsigned kTimeoutSeconds = 30;
// What any run may use: the program itself (more under sanitizers) and a small multiple of its
// input. A reader that believes a header's claimed count blows far past this.
constexpr long kBaseRssKb = 256 * 1024;
constexpr long kRssKbPerInputByte = 16;  // generous: meshes and their BVH per file byte

struct ProcessRun {
  int status = -1;  // exit status, or -1 when killed by a signal
  int signal = 0;
  std::string err;
  long maxRssKb = 0;
};

// Runs kousen with `args` in `dir`, stdin and stdout on /dev/null, stderr captured; an alarm
// kills a run that hangs. fork + exec so that wait4 reports the child's peak memory.
ProcessRun kousen(const std::vector<std::string>& args, const fs::path& dir) {
  static int calls = 0;
  const std::string errFile =
      (fs::temp_directory_path() /
       ("kousen-bad-input-" + std::to_string(::getpid()) + "-" + std::to_string(calls++) + ".txt"))
          .string();
  std::vector<std::string> all{KOUSEN_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string cwd = dir.string();

  const pid_t pid = ::fork();
  if (pid == 0) {  // only async-signal-safe calls until exec
    const int err = ::open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = ::open("/dev/null", O_RDWR);
    if (err < 0 || null < 0 || ::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::dup2(null, 0);
    ::dup2(null, 1);
    ::dup2(err, 2);
    ::alarm(kTimeoutSeconds);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ProcessRun r;
  int raw = 0;
  rusage usage{};
  if (pid < 0 || ::wait4(pid, &raw, 0, &usage) != pid) return r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.signal = WIFSIGNALED(raw) ? WTERMSIG(raw) : 0;
  r.maxRssKb = usage.ru_maxrss;
  std::stringstream text;
  text << std::ifstream(errFile).rdbuf();
  r.err = text.str();
  fs::remove(errFile);
  return r;
}

// The command that reads a corpus file of this kind (relative to kCorpus).
std::vector<std::string> commandFor(const std::string& file) {
  const std::string ext = fs::path(file).extension().string();
  const std::string out =
      (fs::temp_directory_path() / ("kousen-bad-input-out-" + std::to_string(::getpid()))).string();
  if (ext == ".json") return {"render", file, "--quiet", "-o", out + ".png"};
  if (ext == ".rays")
    return {"trace", (fs::path(KOUSEN_SOURCE_DIR) / "scenes/models/cornell_box.obj").string(),
            file};
  if (ext == ".png" || ext == ".exr" || ext == ".pfm" || ext == ".hdr" || ext == ".jpg" ||
      ext == ".tga")
    return {"compare", file, file};
  return {"rays", file, "--kind", "primary", "-n", "16", "-o", out + ".rays"};
}

// expected.txt: "<file>: <text the message must contain>", or "(support file)".
std::map<std::string, std::string> manifest() {
  std::map<std::string, std::string> m;
  std::ifstream in(kCorpus / "expected.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t colon = line.find(": ");
    if (colon != std::string::npos) m[line.substr(0, colon)] = line.substr(colon + 2);
  }
  return m;
}

// Checks one run against the contract: status 2, one line naming `name` and containing
// `fragment`, no crash, no hang, bounded memory.
void expectRefused(const ProcessRun& r, const std::string& name, const std::string& fragment,
                   uint64_t inputBytes) {
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal
                         << (r.signal == SIGALRM ? " (hung)" : " (crashed)") << "\n"
                         << r.err;
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line:\n" << r.err;
  EXPECT_TRUE(r.err.starts_with("kousen: error: ")) << r.err;
  EXPECT_NE(r.err.find(name), std::string::npos) << "the message does not name " << name << ":\n"
                                                 << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << "expected '" << fragment << "' in:\n"
                                                     << r.err;
  EXPECT_LE(r.maxRssKb, kBaseRssKb + long(inputBytes) * kRssKbPerInputByte / 1024)
      << "peak memory " << r.maxRssKb << " KB for a " << inputBytes << "-byte input";
}

class BadInput : public ::testing::TestWithParam<std::string> {};

TEST_P(BadInput, IsRefusedWithOneClearMessage) {
  const std::string file = GetParam();
  const auto m = manifest();
  const std::string expected = m.at(file);
  const ProcessRun r = kousen(commandFor(file), kCorpus);
  expectRefused(r, file, expected, fs::file_size(kCorpus / file));
}

// Every file of the corpus; without the support files (read by another entry) unless asked.
std::vector<std::string> corpusFiles(bool withSupport) {
  const auto m = manifest();
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(kCorpus)) {
    const std::string f = fs::relative(e.path(), kCorpus).string();
    const auto it = m.find(f);
    if (e.is_regular_file() && f != "expected.txt" &&
        (withSupport || it == m.end() || it->second != "(support file)"))
      files.push_back(f);
  }
  std::sort(files.begin(), files.end());
  return files;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(corpusFiles(false)),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(BadInputCorpus, EveryFileHasAnExpectationAndEveryExpectationAFile) {
  const auto m = manifest();
  const auto files = corpusFiles(true);
  EXPECT_GE(files.size(), 60u);
  for (const auto& f : files) EXPECT_TRUE(m.count(f)) << f << " is not in expected.txt";
  for (const auto& [f, text] : m) EXPECT_TRUE(fs::exists(kCorpus / f)) << f << " is missing";
}

// A scratch folder for the cases made at run time.
fs::path scratch() {
  const fs::path dir =
      fs::temp_directory_path() / ("kousen-bad-inputs-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

TEST(BadInputs, MissingFilesFoldersAndPipes) {
  const fs::path dir = scratch();
  const fs::path fifo = dir / "pipe.json", meshFifo = dir / "pipe.obj";
  ::mkfifo(fifo.c_str(), 0644);
  ::mkfifo(meshFifo.c_str(), 0644);
  std::ofstream(dir / "fifo-mesh.json") << R"({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
            "objects": [{"type": "mesh", "file": "pipe.obj"}]})";
  fs::create_directories(dir / "folder.json");
  struct Case {
    std::vector<std::string> args;
    std::string name, fragment;
  };
  const Case cases[] = {
      {{"render", "no-such-scene.json"}, "no-such-scene.json", "No such file or directory"},
      {{"render", "folder.json"}, "folder.json", "is a directory, not a scene file"},
      {{"render", "pipe.json"}, "pipe.json", "not a regular file"},
      {{"render", "fifo-mesh.json"}, "pipe.obj", "not a regular file"},
      {{"rays", "pipe.obj", "--kind", "primary", "-o", "x.rays"}, "pipe.obj", "not a regular file"},
      {{"rays", "no-such.ply", "--kind", "primary", "-o", "x.rays"},
       "no-such.ply",
       "No such file or directory"},
      {{"compare", "pipe.json", "no-such.png"}, "pipe.json", "not a regular file"},
      {{"compare", "no-such.png", "no-such.png"}, "no-such.png", "No such file or directory"},
      {{"trace", "no-such.obj", "no-such.rays"}, "no-such.obj", "No such file or directory"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args[0] + " " + c.args[1]);
    expectRefused(kousen(c.args, dir), c.name, c.fragment, 0);
  }
}

TEST(BadInputs, UnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads files whatever their mode";
  const fs::path file = scratch() / "locked.json";
  std::ofstream(file) << "{}";
  fs::permissions(file, fs::perms::none);
  expectRefused(kousen({"render", "locked.json"}, file.parent_path()), "locked.json",
                "Permission denied", 2);
}

// Deeper than any recursive parser's stack: must be an error, not a stack overflow.
TEST(BadInputs, DeeplyNestedJson) {
  const fs::path dir = scratch();
  const size_t depth = 1'000'000;
  std::ofstream(dir / "deep.json")
      << "{\"camera\": " << std::string(depth, '[') << std::string(depth, ']') << "}";
  expectRefused(kousen({"render", "deep.json"}, dir), "deep.json", "camera: expected an object",
                2 * depth);
  std::ofstream(dir / "deep-open.json") << std::string(depth, '[');
  expectRefused(kousen({"render", "deep-open.json"}, dir), "deep-open.json", "JSON syntax error",
                depth);
}

}  // namespace
}  // namespace kousen
