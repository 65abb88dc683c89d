#include "kousen/scene/mesh_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "kousen/scene/error.h"
#include "kousen/scene/obj_reader.h"
#include "kousen/scene/ply_reader.h"

namespace kousen {

void checkReadableFile(const std::filesystem::path& path, const char* what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a directory, not a {} file", path.string(), what));
  if (!std::ifstream(path).good())
    throw InputError(
        fmt::format("{}: cannot read {}: {}", path.string(), what, std::strerror(errno)));
}

MeshFile readMeshFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".obj") return readObj(path);
  if (ext == ".ply") return readPly(path);
  throw InputError(
      fmt::format("{}: unknown mesh format '{}'; use .obj or .ply", path.string(), ext));
}

}  // namespace kousen
