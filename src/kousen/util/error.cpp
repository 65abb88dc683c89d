#include "kousen/util/error.h"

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

std::string printable(std::string_view m) {
  std::string out;
  for (size_t i = 0; i < m.size();) {
    const auto c = static_cast<unsigned char>(m[i]);
    // The length of the UTF-8 sequence starting here, or 0 when it is not a valid one.
    size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (n > 1 && (i + n > m.size() || c == 0xc0 || c == 0xc1 || c > 0xf4)) n = 0;
    for (size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(m[i + k]) >> 6) != 2) n = 0;
    if (n == 0 || (n == 1 && (c < 0x20 || c == 0x7f))) {
      out += fmt::format("\\x{:02x}", c);
      ++i;
    } else {
      out.append(m.substr(i, n));
      i += n;
    }
  }
  return out;
}

}  // namespace kousen
