#include "kousen/scene/obj_reader.h"

#include <fmt/format.h>
#include <tiny_obj_loader.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "kousen/util/error.h"

namespace kousen {

namespace {

Material fromMtl(const tinyobj::material_t& m, const std::string& file) {
  auto colour = [&](const tinyobj::real_t* c, const char* key) {
    const Rgb v{c[0], c[1], c[2]};
    if (!isFinite(v) || v.r < 0 || v.g < 0 || v.b < 0)
      throw InputError(
          fmt::format("{}: material '{}': {} must be three finite numbers ≥ 0", file, m.name, key));
    return v;
  };
  Material out;
  out.name = m.name;
  out.diffuse = colour(m.diffuse, "Kd");
  out.ambient = out.diffuse;  // Ka is ignored, as documented: ambient reflectance is k_d
  out.specular = colour(m.specular, "Ks");
  if (!(m.shininess >= 0 && m.shininess <= 1e6f))
    throw InputError(fmt::format("{}: material '{}': Ns must be between 0 and 1e6", file, m.name));
  out.shininess = m.shininess;
  if (!(m.dissolve >= 0 && m.dissolve <= 1))
    throw InputError(fmt::format("{}: material '{}': d must be between 0 and 1", file, m.name));
  out.transparency = Rgb{1.0f - float(m.dissolve)};
  out.emission = colour(m.emission, "Ke");
  return out;
}

std::string firstLine(const std::string& s) {
  std::string line = s.substr(0, s.find('\n'));
  return line.empty() ? "malformed file" : line;
}

// tinyobjloader reads what it cannot parse as 0 ("nan", "1e999", "x") and indices through
// atoi, whose overflow is undefined: either would be a silently wrong mesh. So every number of
// the vertex and face lines is checked first, with the line it is on. The same pass collects
// the material libraries the file names (for the list of files a scene read).
std::vector<std::string> checkNumbers(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::vector<std::string> libraries;
  for (size_t number = 1; std::getline(in, line); ++number) {
    const std::string_view l(line);
    if (l.starts_with("mtllib ")) {
      std::istringstream names(line.substr(7));
      for (std::string name; names >> name;) libraries.push_back(name);
      continue;
    }
    const bool vertex =
        l.starts_with("v ") || l.starts_with("vn ") || l.starts_with("vt ") || l.starts_with("v\t");
    const bool face = l.starts_with("f ") || l.starts_with("f\t");
    if (!vertex && !face) continue;
    size_t i = l.find_first_of(" \t");
    while (i < l.size()) {
      i = l.find_first_not_of(" \t\r", i);
      if (i == std::string_view::npos) break;
      const size_t end = std::min(l.find_first_of(" \t\r", i), l.size());
      const std::string_view token = l.substr(i, end - i);
      auto fail = [&](const char* what) {
        throw InputError(fmt::format("{}:{}: '{}' is not {}", path.string(), number, token, what));
      };
      if (vertex) {
        double v = 0;
        const auto [p, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
        if (ec != std::errc() || p != token.data() + token.size() || !std::isfinite(v))
          fail("a finite number");
      } else {  // v, v/t, v//n, v/t/n: each a non-zero 32-bit integer, or empty
        for (size_t s = 0; s <= token.size();) {
          const size_t slash = std::min(token.find('/', s), token.size());
          const std::string_view part = token.substr(s, slash - s);
          int32_t v = 0;
          const auto [p, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
          if (!(part.empty() && s > 0) &&
              (ec != std::errc() || p != part.data() + part.size() || v == 0))
            fail("a vertex reference (indices are non-zero 32-bit integers)");
          s = slash + 1;
        }
      }
      i = end;
    }
  }
  return libraries;
}

}  // namespace

MeshFile readObj(const std::filesystem::path& path) {
  const std::string name = path.string();
  checkReadableFile(path, "mesh");
  const std::vector<std::string> libraries = checkNumbers(path);

  tinyobj::ObjReaderConfig config;
  config.triangulate = false;  // we fan polygons ourselves, after checking every index
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(name, config))
    throw InputError(fmt::format("{}: {}", name, firstLine(reader.Error())));

  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  MeshFile out;
  out.files.push_back(path);
  for (const std::string& library : libraries) {
    std::error_code ec;
    const std::filesystem::path mtl = path.parent_path() / library;  // tinyobj looks there
    if (std::filesystem::is_regular_file(mtl, ec)) out.files.push_back(mtl);
  }
  if (!reader.Warning().empty())
    out.warnings.push_back(fmt::format("{}: {}", name, firstLine(reader.Warning())));
  for (const auto& m : reader.GetMaterials()) out.materials.push_back(fromMtl(m, name));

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
  auto vertexFor = [&](const tinyobj::index_t& idx, const std::string& shape, size_t face) {
    auto check = [&](int i, size_t n, const char* what) {
      if (i < 0 || size_t(i) >= n)
        throw InputError(fmt::format("{}: face {}{} refers to {} {}, but the file has {}", name,
                                     face + 1, shape.empty() ? "" : " of '" + shape + "'", what,
                                     i + 1, n));
    };
    check(idx.vertex_index, nv, "vertex");
    if (idx.normal_index >= 0) check(idx.normal_index, nn, "normal");
    if (idx.texcoord_index >= 0) check(idx.texcoord_index, nt, "uv");
    allHaveNormals &= idx.normal_index >= 0;
    allHaveUvs &= idx.texcoord_index >= 0;
    const Key key{idx.vertex_index, idx.normal_index, idx.texcoord_index};
    auto [it, inserted] = vertexOf.try_emplace(key, uint32_t(keys.size()));
    if (inserted) keys.push_back(key);
    return it->second;
  };
  for (const auto& shape : reader.GetShapes()) {
    const auto& m = shape.mesh;
    size_t offset = 0;
    for (size_t f = 0; f < m.num_face_vertices.size(); ++f) {
      const size_t arity = m.num_face_vertices[f];
      const int mat = f < m.material_ids.size() ? m.material_ids[f] : -1;
      // A polygon becomes the fan (v0, v[k], v[k+1]); lines and points (arity < 3) add nothing.
      for (size_t k = 1; k + 1 < arity; ++k) {
        mesh->indices.push_back(vertexFor(m.indices[offset], shape.name, f));
        mesh->indices.push_back(vertexFor(m.indices[offset + k], shape.name, f));
        mesh->indices.push_back(vertexFor(m.indices[offset + k + 1], shape.name, f));
        out.triangleMaterial.push_back(mat >= 0 && size_t(mat) < out.materials.size() ? mat : -1);
      }
      offset += arity;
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
