#include "kousen/util/atomic_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace kousen {

void replaceAtomically(const std::filesystem::path& given,
                       const std::function<void(const std::filesystem::path& tmp)>& write) {
  std::error_code ec;
  const auto status = std::filesystem::status(given, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    write(given);  // renaming over a device would put a file in its place
    return;
  }
  std::filesystem::path path = given;
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(given, ec))) {
    const std::filesystem::path target = std::filesystem::weakly_canonical(given, ec);
    if (!ec) path = target;
  }
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const std::filesystem::path tmp =
      dir / fmt::format(".{}.kousen-{}.tmp", path.filename().string(), ::getpid());
  try {
    write(tmp);
    std::filesystem::rename(tmp, path);
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

void writeTextAtomically(const std::filesystem::path& path, const std::string& text) {
  replaceAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out)
      throw std::runtime_error(
          fmt::format("{}: cannot write: {}", path.string(), std::strerror(errno)));
  });
}

}  // namespace kousen
