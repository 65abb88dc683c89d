#include "kousen/util/atomic_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace kousen {

void replaceAtomically(const std::filesystem::path& path,
                       const std::function<void(const std::filesystem::path& tmp)>& write) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const std::filesystem::path tmp =
      dir / fmt::format(".{}.kousen-{}.tmp", path.filename().string(), ::getpid());
  try {
    write(tmp);
    std::filesystem::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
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
