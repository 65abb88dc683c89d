#pragma once
// Helpers for the fuzz targets: readers that take a path get the input through a file of this
// process's own.

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace kousen::fuzz {

// The files handed out, removed when the process exits (a timed libFuzzer run ends with exit();
// a crash's input is kept by libFuzzer itself).
struct TempFiles {
  std::set<std::filesystem::path> paths;
  ~TempFiles() {
    std::error_code ignored;
    for (const auto& path : paths) std::filesystem::remove(path, ignored);
  }
};

inline std::filesystem::path asFile(const uint8_t* data, size_t size, const std::string& extension) {
  static TempFiles files;
  const auto path = std::filesystem::temp_directory_path() /
                    ("kousen-fuzz-" + std::to_string(::getpid()) + extension);
  files.paths.insert(path);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

}  // namespace kousen::fuzz
