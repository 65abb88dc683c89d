#include "kousen/scene/error.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace kousen {

void checkReadableFile(const std::filesystem::path& path, const char* what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a directory, not a {} file", path.string(), what));
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw InputError(fmt::format("{}: not a regular file", path.string()));
  if (!std::ifstream(path).good())
    throw InputError(
        fmt::format("{}: cannot read {}: {}", path.string(), what, std::strerror(errno)));
}

}  // namespace kousen
