#include "kousen/scene/mesh_file.h"

#include <fmt/format.h>

#include <algorithm>

#include "kousen/scene/gltf_reader.h"
#include "kousen/scene/obj_reader.h"
#include "kousen/scene/ply_reader.h"
#include "kousen/util/error.h"

namespace kousen {

namespace {

// Appends `part` to `all`, renumbering its vertices and materials.
void append(MeshFile& all, MeshFile&& part) {
  if (!all.mesh) {
    all = std::move(part);
    return;
  }
  TriangleMesh& a = *all.mesh;
  const TriangleMesh& b = *part.mesh;
  // Normals and uv survive only if every part has them.
  if (a.normals.size() != a.positions.size() || b.normals.size() != b.positions.size())
    a.normals.clear();
  else
    a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
  if (a.uvs.size() != a.positions.size() || b.uvs.size() != b.positions.size())
    a.uvs.clear();
  else
    a.uvs.insert(a.uvs.end(), b.uvs.begin(), b.uvs.end());
  const uint32_t base = uint32_t(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (uint32_t i : b.indices) a.indices.push_back(base + i);
  const int materialBase = int(all.materials.size());
  for (int m : part.triangleMaterial) all.triangleMaterial.push_back(m < 0 ? m : m + materialBase);
  all.materials.insert(all.materials.end(), part.materials.begin(), part.materials.end());
  all.warnings.insert(all.warnings.end(), part.warnings.begin(), part.warnings.end());
  all.files.insert(all.files.end(), part.files.begin(), part.files.end());
}

}  // namespace

namespace {

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

bool isMeshExtension(const std::string& ext) {
  return ext == ".obj" || ext == ".ply" || ext == ".gltf" || ext == ".glb";
}

}  // namespace

MeshFile readMeshFile(const std::filesystem::path& path, uint64_t maxBytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    // A folder of parts (such as a scene exported as one PLY per object): all of them, in
    // file-name order, as one mesh.
    std::vector<std::filesystem::path> parts;
    for (const auto& entry : std::filesystem::directory_iterator(path))
      if (entry.is_regular_file() && isMeshExtension(lowerExtension(entry.path())))
        parts.push_back(entry.path());
    if (parts.empty())
      throw InputError(
          fmt::format("{}: a folder with no .obj, .ply, .gltf or .glb files", path.string()));
    std::sort(parts.begin(), parts.end());
    MeshFile all;
    for (const auto& p : parts) append(all, readMeshFile(p, maxBytes));
    return all;
  }
  const std::string ext = lowerExtension(path);
  if (ext == ".obj") return readObj(path);
  if (ext == ".ply") return readPly(path);
  if (ext == ".gltf" || ext == ".glb") return readGltf(path, maxBytes);
  throw InputError(fmt::format("{}: unknown mesh format '{}'; use .obj, .ply, .gltf or .glb",
                               path.string(), ext));
}

}  // namespace kousen
