#pragma once
// Helpers for the fuzz targets: readers that take a path get the input through a file of this
// process's own.

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace kousen::fuzz {

inline std::filesystem::path asFile(const uint8_t* data, size_t size, const std::string& extension) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("kousen-fuzz-" + std::to_string(::getpid()) + extension);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

}  // namespace kousen::fuzz
