#include "kousen/scene/gltf_reader.h"

#include <fmt/format.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "kousen/math/transform.h"
#include "kousen/util/error.h"

namespace kousen {

namespace {

// tinygltf's file access, narrowed: buffers and images may only be regular files (a URI naming
// /dev/zero or a FIFO would otherwise hang the reader or fill the memory), nothing is written.
bool fileExists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);  // readWholeFile says why a device is refused
}
std::string expandPath(const std::string& path, void*) { return path; }
// The user data of the file callbacks: the most bytes a buffer or image file may have (a small
// .gltf must not make us read a 20 GB file it names), and the list of the files read.
struct FileAccess {
  uint64_t limit;
  std::vector<std::filesystem::path>* files;
};
bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* access) {
  const FileAccess& a = *static_cast<const FileAccess*>(access);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    *err = fmt::format("'{}' is not a regular file", path);
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (!in || ec) {
    *err = fmt::format("cannot read '{}': {}", path, std::strerror(errno));
    return false;
  }
  if (size > a.limit) {
    *err = fmt::format("'{}' has {} MiB, more than the memory limit allows", path, size >> 20);
    return false;
  }
  out->resize(size);
  if (!in.read(reinterpret_cast<char*>(out->data()), std::streamsize(size))) {
    *err = fmt::format("cannot read '{}'", path);
    return false;
  }
  a.files->push_back(path);
  return true;
}
bool refuseWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  *err = "writing is not allowed";
  return false;
}
// Textures are not used yet: keep the bytes undecoded instead of running an image decoder on
// them.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int,
               const unsigned char*, int, void*) {
  return true;
}

// Why a file cannot be read, as one line, without nlohmann's exception tag.
std::string firstLine(const std::string& s) {
  std::string line = s.substr(0, s.find('\n'));
  if (line.starts_with("[json.exception")) line.erase(0, line.find("] ") + 2);
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line.empty() ? "malformed file" : line;
}

// One accessor, checked: every element it names lies inside its buffer.
struct Elements {
  const unsigned char* base = nullptr;
  size_t stride = 0, count = 0;
  int components = 0, componentType = 0;
  bool normalized = false;

  double component(size_t i, int c) const {
    const unsigned char* p = base + i * stride;
    auto as = [&]<typename T>(T) {
      T v;
      std::memcpy(&v, p + c * sizeof(T), sizeof(T));
      return v;
    };
    switch (componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return as(float{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return normalized ? as(uint8_t{}) / 255.0 : as(uint8_t{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return normalized ? as(uint16_t{}) / 65535.0 : as(uint16_t{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        return as(uint32_t{});
      case TINYGLTF_COMPONENT_TYPE_BYTE:
        return normalized ? std::max(as(int8_t{}) / 127.0, -1.0) : as(int8_t{});
      case TINYGLTF_COMPONENT_TYPE_SHORT:
        return normalized ? std::max(as(int16_t{}) / 32767.0, -1.0) : as(int16_t{});
    }
    return 0;
  }
};

std::string typeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
  }
  return fmt::format("an unknown type ({})", type);
}

int componentBytes(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
  }
  return 0;
}

class Reader {
 public:
  Reader(const tinygltf::Model& model, std::string name) : model_(model), name_(std::move(name)) {}

  // `what` names the accessor's use in messages; `type` (TINYGLTF_TYPE_*) and `allowed` the
  // element type and component types that use permits.
  Elements elements(int accessor, const std::string& what, int type,
                    std::initializer_list<int> allowed) const {
    if (accessor < 0 || size_t(accessor) >= model_.accessors.size())
      fail("{} refers to accessor {}, but the file has {}", what, accessor,
           model_.accessors.size());
    const tinygltf::Accessor& a = model_.accessors[accessor];
    const std::string where = fmt::format("accessor {} ({})", accessor, what);
    if (a.sparse.isSparse) fail("{}: sparse accessors are not supported", where);
    if (a.type != type)
      fail("{}: expected type {}, found {}", where, typeName(type), typeName(a.type));
    if (std::find(allowed.begin(), allowed.end(), a.componentType) == allowed.end())
      fail("{}: component type {} is not allowed here", where, a.componentType);
    Elements e;
    const int components = tinygltf::GetNumComponentsInType(type);
    e.components = components;
    e.componentType = a.componentType;
    e.normalized = a.normalized;
    e.count = a.count;
    if (a.count == 0) return e;
    if (a.bufferView < 0 || size_t(a.bufferView) >= model_.bufferViews.size())
      fail("{}: refers to buffer view {}, but the file has {}", where, a.bufferView,
           model_.bufferViews.size());
    const tinygltf::BufferView& v = model_.bufferViews[a.bufferView];
    if (v.buffer < 0 || size_t(v.buffer) >= model_.buffers.size())
      fail("buffer view {}: refers to buffer {}, but the file has {}", a.bufferView, v.buffer,
           model_.buffers.size());
    const size_t bufferSize = model_.buffers[v.buffer].data.size();
    if (v.byteOffset > bufferSize || v.byteLength > bufferSize - v.byteOffset)
      fail("buffer view {}: bytes {}..{} lie outside buffer {} of {} bytes", a.bufferView,
           v.byteOffset, uint64_t(v.byteOffset) + v.byteLength, v.buffer, bufferSize);
    const size_t element = size_t(components) * componentBytes(a.componentType);
    e.stride = v.byteStride ? v.byteStride : element;
    if (e.stride < element)
      fail("buffer view {}: stride {} is smaller than the {} bytes of an element", a.bufferView,
           e.stride, element);
    // The last element must end inside the view: offset + stride·(count−1) + element ≤ length,
    // written so that no term can overflow.
    if (a.byteOffset > v.byteLength || element > v.byteLength - a.byteOffset ||
        a.count - 1 > (v.byteLength - a.byteOffset - element) / e.stride)
      fail("{}: {} elements from byte {} do not fit in buffer view {} of {} bytes", where, a.count,
           a.byteOffset, a.bufferView, v.byteLength);
    e.base = model_.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset;
    return e;
  }

  template <typename... Args>
  [[noreturn]] void fail(fmt::format_string<Args...> f, Args&&... args) const {
    throw InputError(fmt::format("{}: {}", name_, fmt::format(f, std::forward<Args>(args)...)));
  }

 private:
  const tinygltf::Model& model_;
  std::string name_;
};

// The node's own transform: its matrix (column-major), or translation · rotation · scale.
std::optional<Transform> localTransform(const tinygltf::Node& node, const Reader& r, int index) {
  Matrix4 m = Matrix4::identity();
  auto finite = [&](const std::vector<double>& v, size_t n, const char* key) {
    if (v.size() != n) r.fail("node {}: '{}' must have {} numbers", index, key, n);
    for (double x : v)
      if (!std::isfinite(x) || std::abs(x) > 1e18)
        r.fail("node {}: '{}' is not finite", index, key);
  };
  if (!node.matrix.empty()) {
    finite(node.matrix, 16, "matrix");
    if (node.matrix[3] != 0 || node.matrix[7] != 0 || node.matrix[11] != 0 || node.matrix[15] != 1)
      r.fail("node {}: 'matrix' is not affine (its last row must be 0 0 0 1)", index);
    for (int row = 0; row < 4; ++row)
      for (int col = 0; col < 4; ++col) m.m[row][col] = float(node.matrix[col * 4 + row]);
  } else {
    Vec3 t{0.0f}, s{1.0f};
    double q[4] = {0, 0, 0, 1};  // x, y, z, w
    if (!node.translation.empty()) {
      finite(node.translation, 3, "translation");
      t = {float(node.translation[0]), float(node.translation[1]), float(node.translation[2])};
    }
    if (!node.scale.empty()) {
      finite(node.scale, 3, "scale");
      s = {float(node.scale[0]), float(node.scale[1]), float(node.scale[2])};
    }
    if (!node.rotation.empty()) {
      finite(node.rotation, 4, "rotation");
      const double len =
          std::sqrt(node.rotation[0] * node.rotation[0] + node.rotation[1] * node.rotation[1] +
                    node.rotation[2] * node.rotation[2] + node.rotation[3] * node.rotation[3]);
      if (!(len > 0)) r.fail("node {}: 'rotation' is not a unit quaternion", index);
      for (int k = 0; k < 4; ++k) q[k] = node.rotation[k] / len;
    }
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    const double rot[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                              {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                              {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    const float sc[3] = {s.x, s.y, s.z}, tr[3] = {t.x, t.y, t.z};
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) m.m[row][col] = float(rot[row][col] * sc[col]);
      m.m[row][3] = tr[row];
    }
  }
  Matrix4 inv;
  if (!m.inverse(&inv)) return std::nullopt;
  return Transform(m, inv);
}

Material fromGltf(const tinygltf::Material& m, const Reader& r, int index) {
  const auto& c = m.pbrMetallicRoughness.baseColorFactor;
  if (c.size() != 4) r.fail("material {}: 'baseColorFactor' must have 4 numbers", index);
  for (double x : c)
    if (!(x >= 0 && x <= 1))
      r.fail("material {} ('{}'): 'baseColorFactor' must lie in [0, 1]", index, m.name);
  Material out;
  out.name = m.name.empty() ? fmt::format("gltf-material-{}", index) : m.name;
  out.diffuse = Rgb{float(c[0]), float(c[1]), float(c[2])};
  out.ambient = out.diffuse;
  if (m.alphaMode == "BLEND") out.transparency = Rgb{1.0f - float(c[3])};
  return out;
}

}  // namespace

MeshFile readGltf(const std::filesystem::path& path, uint64_t maxBytes) {
  const std::string name = path.string();
  checkReadableFile(path, "mesh");

  std::vector<std::filesystem::path> files;
  FileAccess access{maxBytes, &files};
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&fileExists, &expandPath, &readWholeFile, &refuseWrite, &access});
  loader.SetImageLoader(&skipImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return std::tolower(ch); });
  const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, name)
                                : loader.LoadASCIIFromFile(&model, &err, &warn, name);
  if (!ok) throw InputError(fmt::format("{}: {}", name, firstLine(err.empty() ? warn : err)));
  const Reader r(model, name);
  for (const std::string& e : model.extensionsRequired)
    r.fail("requires the extension {}, which Kousen does not support", e);

  MeshFile out;
  out.files = std::move(files);
  if (!warn.empty()) out.warnings.push_back(fmt::format("{}: {}", name, firstLine(warn)));
  for (size_t i = 0; i < model.materials.size(); ++i)
    out.materials.push_back(fromGltf(model.materials[i], r, int(i)));

  // The node forest of the default scene (or of every scene's roots when none is named).
  std::vector<int> roots;
  if (model.defaultScene >= 0 && size_t(model.defaultScene) < model.scenes.size())
    roots = model.scenes[model.defaultScene].nodes;
  else if (!model.scenes.empty())
    roots = model.scenes[0].nodes;
  struct Placed {
    int mesh;
    Transform toWorld;
  };
  std::vector<Placed> placed;
  std::vector<bool> seen(model.nodes.size());
  std::vector<std::pair<int, Transform>> stack;  // iterative: node chains may be very long
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, Transform());
  size_t singular = 0;
  while (!stack.empty()) {
    auto [index, parent] = stack.back();
    stack.pop_back();
    if (index < 0 || size_t(index) >= model.nodes.size())
      r.fail("the node tree refers to node {}, but the file has {}", index, model.nodes.size());
    // glTF's hierarchy is a forest: a node seen twice means a cycle or a second parent.
    if (seen[index])
      r.fail("node {} appears twice in the node tree (a cycle or two parents)", index);
    seen[index] = true;
    const tinygltf::Node& node = model.nodes[index];
    const std::optional<Transform> local = localTransform(node, r, index);
    if (!local) {  // a zero scale hides the subtree: nothing of it can be seen
      ++singular;
      continue;
    }
    const Transform world = local->then(parent);
    if (node.mesh >= 0) {
      if (size_t(node.mesh) >= model.meshes.size())
        r.fail("node {} refers to mesh {}, but the file has {}", index, node.mesh,
               model.meshes.size());
      placed.push_back({node.mesh, world});
    }
    for (auto c = node.children.rbegin(); c != node.children.rend(); ++c)
      stack.emplace_back(*c, world);
  }
  if (singular)
    out.warnings.push_back(fmt::format(
        "{}: skipped {} node(s) with a singular (zero-scale) transform", name, singular));

  // Each placement is a copy of its mesh: refuse before copying if the copies would not fit.
  uint64_t bytes = 0;
  for (const Placed& p : placed)
    for (const tinygltf::Primitive& prim : model.meshes[p.mesh].primitives) {
      // Counts come from the file: capped before they are multiplied, and the sum checked as
      // it grows, so no product or total can wrap around.
      const uint64_t cap = uint64_t(1) << 40;
      auto count = [&](int a) -> uint64_t {
        return a >= 0 && size_t(a) < model.accessors.size()
                   ? std::min<uint64_t>(model.accessors[a].count, cap)
                   : 0;
      };
      const auto pos = prim.attributes.find("POSITION");
      const uint64_t vertices = pos == prim.attributes.end() ? 0 : count(pos->second);
      const uint64_t corners = prim.indices >= 0 ? count(prim.indices) : vertices;
      bytes += vertices * sizeof(Vec3) * 2 + vertices * sizeof(Vec2) + corners * 4 * 8;
      if (bytes > maxBytes)
        r.fail("its nodes place more than {} MiB of triangles, more than the memory limit allows",
               maxBytes >> 20);
    }

  auto mesh = std::make_shared<TriangleMesh>();
  bool allHaveNormals = true, allHaveUvs = true;
  size_t skippedPrimitives = 0;
  for (const Placed& p : placed) {
    const tinygltf::Mesh& m = model.meshes[p.mesh];
    for (size_t k = 0; k < m.primitives.size(); ++k) {
      const tinygltf::Primitive& prim = m.primitives[k];
      const std::string what = fmt::format("mesh {} primitive {}", p.mesh, k);
      if (prim.mode < TINYGLTF_MODE_TRIANGLES || prim.mode > TINYGLTF_MODE_TRIANGLE_FAN) {
        ++skippedPrimitives;  // points and lines have no area
        continue;
      }
      const auto pos = prim.attributes.find("POSITION");
      if (pos == prim.attributes.end()) r.fail("{} has no POSITION", what);
      const Elements positions = r.elements(pos->second, what + " POSITION", TINYGLTF_TYPE_VEC3,
                                            {TINYGLTF_COMPONENT_TYPE_FLOAT});
      const uint32_t base = uint32_t(mesh->positions.size());
      if (positions.count > std::numeric_limits<uint32_t>::max() - base)
        r.fail("{}: more than 2^32 vertices in all", what);
      for (size_t i = 0; i < positions.count; ++i) {
        const Vec3 v{float(positions.component(i, 0)), float(positions.component(i, 1)),
                     float(positions.component(i, 2))};
        if (!isFinite(v)) r.fail("{}: vertex {} has a non-finite coordinate", what, i);
        mesh->positions.push_back(p.toWorld.point(v));
      }
      if (auto n = prim.attributes.find("NORMAL"); n != prim.attributes.end() && allHaveNormals) {
        const Elements normals = r.elements(n->second, what + " NORMAL", TINYGLTF_TYPE_VEC3,
                                            {TINYGLTF_COMPONENT_TYPE_FLOAT});
        if (normals.count != positions.count)
          r.fail("{}: {} normals for {} vertices", what, normals.count, positions.count);
        for (size_t i = 0; i < normals.count; ++i) {
          const Vec3 v{float(normals.component(i, 0)), float(normals.component(i, 1)),
                       float(normals.component(i, 2))};
          if (!isFinite(v)) r.fail("{}: normal {} is not finite", what, i);
          mesh->normals.push_back(p.toWorld.normal(v));
        }
      } else {
        allHaveNormals = false;
      }
      if (auto t = prim.attributes.find("TEXCOORD_0"); t != prim.attributes.end() && allHaveUvs) {
        const Elements uvs =
            r.elements(t->second, what + " TEXCOORD_0", TINYGLTF_TYPE_VEC2,
                       {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                        TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
        if (uvs.count != positions.count)
          r.fail("{}: {} texture coordinates for {} vertices", what, uvs.count, positions.count);
        for (size_t i = 0; i < uvs.count; ++i) {
          // glTF's v runs down from the image's top; Kousen's runs up from its bottom.
          const Vec2 uv{float(uvs.component(i, 0)), 1 - float(uvs.component(i, 1))};
          if (!std::isfinite(uv.x) || !std::isfinite(uv.y))
            r.fail("{}: texture coordinate {} is not finite", what, i);
          mesh->uvs.push_back(uv);
        }
      } else {
        allHaveUvs = false;
      }

      // The corners, then the triangles the mode makes of them.
      std::vector<uint32_t> corners;
      if (prim.indices >= 0) {
        const Elements idx = r.elements(
            prim.indices, what + " indices", TINYGLTF_TYPE_SCALAR,
            {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
             TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
        corners.resize(idx.count);
        for (size_t i = 0; i < idx.count; ++i) {
          const double v = idx.component(i, 0);
          if (v >= double(positions.count))
            r.fail("{}: index {} is {}, but the primitive has {} vertices", what, i, v,
                   positions.count);
          corners[i] = uint32_t(v);
        }
      } else {
        corners.resize(positions.count);
        for (size_t i = 0; i < corners.size(); ++i) corners[i] = uint32_t(i);
      }
      const int material = prim.material;
      if (material >= int(out.materials.size()))
        r.fail("{} refers to material {}, but the file has {}", what, material,
               out.materials.size());
      // A mirroring transform turns counter-clockwise into clockwise: keep the front side.
      const bool flip = p.toWorld.swapsHandedness();
      auto triangle = [&](uint32_t a, uint32_t b, uint32_t c) {
        if (flip) std::swap(b, c);
        mesh->indices.insert(mesh->indices.end(), {base + a, base + b, base + c});
        out.triangleMaterial.push_back(material);
      };
      if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
        if (corners.size() % 3)
          r.fail("{}: {} corners is not a whole number of triangles", what, corners.size());
        for (size_t i = 0; i + 2 < corners.size(); i += 3)
          triangle(corners[i], corners[i + 1], corners[i + 2]);
      } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (size_t i = 0; i + 2 < corners.size(); ++i)  // every other one flipped: one winding
          i % 2 ? triangle(corners[i + 1], corners[i], corners[i + 2])
                : triangle(corners[i], corners[i + 1], corners[i + 2]);
      } else {
        for (size_t i = 1; i + 1 < corners.size(); ++i)
          triangle(corners[0], corners[i], corners[i + 1]);
      }
    }
  }
  if (!allHaveNormals) mesh->normals.clear();
  if (!allHaveUvs) mesh->uvs.clear();
  if (skippedPrimitives)
    out.warnings.push_back(
        fmt::format("{}: skipped {} point or line primitive(s)", name, skippedPrimitives));
  if (mesh->indices.empty()) r.fail("its default scene contains no triangles");
  out.mesh = std::move(mesh);
  return out;
}

}  // namespace kousen
