#pragma once
// Running the real kousen binary (or a command around it, such as mpirun) from a test: its exit
// status, stderr and stdout.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace kousen {

struct CliRun {
  int status;
  std::string err;
  std::string out;
};

inline CliRun runCommand(const std::string& command) {
  namespace fs = std::filesystem;
  // ctest runs tests in parallel processes: each call gets a stderr file of its own.
  static int calls = 0;
  const fs::path errFile =
      fs::temp_directory_path() /
      ("kousen-cli-stderr-" + std::to_string(::getpid()) + "-" + std::to_string(calls++) + ".txt");
  const fs::path outFile = errFile.string() + ".out";
  const std::string cmd =
      command + " 2>" + errFile.string() + " >" + outFile.string() + " </dev/null";
  const int raw = std::system(cmd.c_str());
  std::stringstream err, out;
  err << std::ifstream(errFile).rdbuf();
  out << std::ifstream(outFile).rdbuf();
  fs::remove(errFile);
  fs::remove(outFile);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, err.str(), out.str()};
}

inline CliRun kousen(const std::string& args) {
  return runCommand(std::string(KOUSEN_BINARY) + " " + args);
}

inline std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / name;
}

inline std::string readFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace kousen
