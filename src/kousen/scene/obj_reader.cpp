#include "kousen/scene/obj_reader.h"

#include <fmt/format.h>
#include <tiny_obj_loader.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <unordered_map>

#include "kousen/scene/error.h"

namespace kousen {

namespace {

Material fromMtl(const tinyobj::material_t& m) {
  Material out;
  out.name = m.name;
  out.diffuse = {m.diffuse[0], m.diffuse[1], m.diffuse[2]};
  out.ambient = out.diffuse;  // Ka is ignored, as documented: ambient reflectance is k_d
  out.specular = {m.specular[0], m.specular[1], m.specular[2]};
  out.shininess = std::max(0.0f, float(m.shininess));
  out.transparency = Rgb{std::clamp(1.0f - float(m.dissolve), 0.0f, 1.0f)};
  return out;
}

std::string firstLine(const std::string& s) {
  std::string line = s.substr(0, s.find('\n'));
  return line.empty() ? "malformed file" : line;
}

}  // namespace

ObjMesh readObj(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: is a directory, not a mesh file", name));
  if (!std::ifstream(path).good())
    throw InputError(fmt::format("{}: cannot read mesh: {}", name, std::strerror(errno)));

  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(name, config))
    throw InputError(fmt::format("{}: {}", name, firstLine(reader.Error())));

  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  ObjMesh out;
  if (!reader.Warning().empty())
    out.warnings.push_back(fmt::format("{}: {}", name, firstLine(reader.Warning())));
  for (const auto& m : reader.GetMaterials()) out.materials.push_back(fromMtl(m));

  auto mesh = std::make_shared<TriangleMesh>();
  const size_t nv = attrib.vertices.size() / 3, nn = attrib.normals.size() / 3,
               nt = attrib.texcoords.size() / 2;
  for (size_t i = 0; i < attrib.vertices.size(); ++i)
    if (!std::isfinite(attrib.vertices[i]))
      throw InputError(fmt::format("{}: vertex {} has a non-finite coordinate", name, i / 3 + 1));

  // A vertex is shared when it repeats the same (position, normal, uv) triple.
  struct Key {
    int v, n, t;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      return std::hash<uint64_t>()((uint64_t(uint32_t(k.v)) << 32) ^
                                   (uint64_t(uint32_t(k.n)) << 16) ^ uint32_t(k.t));
    }
  };
  std::unordered_map<Key, uint32_t, KeyHash> vertexOf;
  bool allHaveNormals = true, allHaveUvs = true;
  std::vector<Key> keys;
  for (const auto& shape : reader.GetShapes()) {
    const auto& m = shape.mesh;
    size_t offset = 0;
    for (size_t f = 0; f < m.num_face_vertices.size(); ++f) {
      const size_t arity = m.num_face_vertices[f];
      if (arity != 3) {  // tinyobjloader leaves faces with fewer than 3 vertices alone
        offset += arity;
        continue;
      }
      for (size_t k = 0; k < 3; ++k) {
        const tinyobj::index_t& idx = m.indices[offset + k];
        if (idx.vertex_index < 0 || size_t(idx.vertex_index) >= nv)
          throw InputError(
              fmt::format("{}: face {} of '{}' refers to vertex {}, but the file has {}", name,
                          f + 1, shape.name, idx.vertex_index + 1, nv));
        if (idx.normal_index >= 0 && size_t(idx.normal_index) >= nn)
          throw InputError(
              fmt::format("{}: face {} of '{}' refers to normal {}, but the file has {}", name,
                          f + 1, shape.name, idx.normal_index + 1, nn));
        if (idx.texcoord_index >= 0 && size_t(idx.texcoord_index) >= nt)
          throw InputError(fmt::format("{}: face {} of '{}' refers to uv {}, but the file has {}",
                                       name, f + 1, shape.name, idx.texcoord_index + 1, nt));
        allHaveNormals &= idx.normal_index >= 0;
        allHaveUvs &= idx.texcoord_index >= 0;
        const Key key{idx.vertex_index, idx.normal_index, idx.texcoord_index};
        auto [it, inserted] = vertexOf.try_emplace(key, uint32_t(keys.size()));
        if (inserted) keys.push_back(key);
        mesh->indices.push_back(it->second);
      }
      const int mat = f < m.material_ids.size() ? m.material_ids[f] : -1;
      out.triangleMaterial.push_back(mat >= 0 && size_t(mat) < out.materials.size() ? mat : -1);
      offset += 3;
    }
  }
  for (const Key& k : keys) {
    mesh->positions.push_back(
        {attrib.vertices[3 * k.v], attrib.vertices[3 * k.v + 1], attrib.vertices[3 * k.v + 2]});
    if (allHaveNormals)
      mesh->normals.push_back(
          {attrib.normals[3 * k.n], attrib.normals[3 * k.n + 1], attrib.normals[3 * k.n + 2]});
    if (allHaveUvs) mesh->uvs.push_back({attrib.texcoords[2 * k.t], attrib.texcoords[2 * k.t + 1]});
  }
  if (mesh->indices.empty()) throw InputError(fmt::format("{}: contains no triangles", name));
  out.mesh = std::move(mesh);
  return out;
}

}  // namespace kousen
