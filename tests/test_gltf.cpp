#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "kousen/scene/gltf_reader.h"
#include "kousen/scene/mesh_file.h"
#include "kousen/util/error.h"
#include "test_util.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t n = uint8_t(bytes[i]) << 16 | uint8_t(bytes[i + 1]) << 8 | uint8_t(bytes[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out += digits[(n >> k) & 63];
  }
  if (i + 1 == bytes.size()) {
    const uint32_t n = uint8_t(bytes[i]) << 16;
    out += {digits[n >> 18], digits[(n >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const uint32_t n = uint8_t(bytes[i]) << 16 | uint8_t(bytes[i + 1]) << 8;
    out += {digits[n >> 18], digits[(n >> 12) & 63], digits[(n >> 6) & 63], '='};
  }
  return out;
}

template <class T>
std::string bytesOf(std::initializer_list<T> values) {
  std::string s(values.size() * sizeof(T), '\0');
  std::memcpy(s.data(), std::data(values), s.size());
  return s;
}

// A glTF document under construction: one buffer, a view and an accessor per array added.
struct Gltf {
  std::string buffer;
  json doc = {{"asset", {{"version", "2.0"}}},
              {"bufferViews", json::array()},
              {"accessors", json::array()}};

  int add(const std::string& bytes, const char* type, int componentType, size_t count) {
    while (buffer.size() % 4) buffer += '\0';
    doc["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", buffer.size()}, {"byteLength", bytes.size()}});
    buffer += bytes;
    doc["accessors"].push_back({{"bufferView", doc["bufferViews"].size() - 1},
                                {"componentType", componentType},
                                {"count", count},
                                {"type", type}});
    return int(doc["accessors"].size()) - 1;
  }
  int positions(std::initializer_list<float> xyz) {
    return add(bytesOf(xyz), "VEC3", 5126, xyz.size() / 3);
  }
  int indices16(std::initializer_list<uint16_t> i) {
    return add(bytesOf(i), "SCALAR", 5123, i.size());
  }
  // One mesh of one primitive; one node placing it; the scene of that node.
  void singleMesh(json primitive, json node = json::object()) {
    doc["meshes"] = {{{"primitives", {primitive}}}};
    node["mesh"] = 0;
    doc["nodes"] = {node};
    doc["scenes"] = {{{"nodes", {0}}}};
    doc["scene"] = 0;
  }
  std::string text() {
    json d = doc;
    d["buffers"] = {{{"byteLength", buffer.size()},
                     {"uri", "data:application/octet-stream;base64," + base64(buffer)}}};
    return d.dump();
  }
};

fs::path writeTemp(const std::string& name, const std::string& bytes) {
  return test::writeTemp("gltf-tests", name, bytes);
}

// ctest runs the tests side by side: each writes a file of its own name.
MeshFile read(Gltf& g, uint64_t maxBytes = uint64_t(1) << 40) {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  return readGltf(writeTemp(test + ".gltf", g.text()), maxBytes);
}

std::string errorOf(const fs::path& path) {
  try {
    readMeshFile(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
std::string errorOf(Gltf& g) { return errorOf(writeTemp("bad.gltf", g.text())); }

Gltf triangle() {
  Gltf g;
  const int p = g.positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  g.singleMesh({{"attributes", {{"POSITION", p}}}});
  return g;
}

TEST(GltfReader, NonIndexedTriangle) {
  Gltf g = triangle();
  const MeshFile m = read(g);
  ASSERT_EQ(m.mesh->triangleCount(), 1u);
  EXPECT_EQ(m.mesh->indices, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(m.mesh->positions[1], Vec3(1, 0, 0));
  EXPECT_TRUE(m.mesh->normals.empty());
  EXPECT_EQ(m.triangleMaterial, std::vector<int>{-1});
}

TEST(GltfReader, IndexedQuadWithNormalsUvsAndMaterial) {
  Gltf g;
  const int p = g.positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
  const int n = g.add(bytesOf<float>({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}), "VEC3", 5126, 4);
  const int uv = g.add(bytesOf<uint8_t>({0, 0, 255, 0, 255, 255, 0, 255}), "VEC2", 5121, 4);
  g.doc["accessors"][uv]["normalized"] = true;
  const int i = g.indices16({0, 1, 2, 0, 2, 3});
  g.doc["materials"] = {
      {{"name", "red"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.1, 0.1, 1}}}}}};
  g.singleMesh({{"attributes", {{"POSITION", p}, {"NORMAL", n}, {"TEXCOORD_0", uv}}},
                {"indices", i},
                {"material", 0}});
  const MeshFile m = read(g);
  EXPECT_EQ(m.mesh->indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  ASSERT_EQ(m.mesh->normals.size(), 4u);
  EXPECT_EQ(m.mesh->normals[3], Vec3(0, 0, 1));
  ASSERT_EQ(m.mesh->uvs.size(), 4u);
  EXPECT_EQ(m.mesh->uvs[2].x, 1.0f);
  EXPECT_EQ(m.mesh->uvs[2].y, 0.0f);  // glTF's v = 1 is the image's bottom: Kousen's v = 0
  EXPECT_EQ(m.mesh->uvs[0].y, 1.0f);
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(m.materials[0].name, "red");
  EXPECT_EQ(m.materials[0].diffuse, Rgb(0.8f, 0.1f, 0.1f));
  EXPECT_EQ(m.triangleMaterial, (std::vector<int>{0, 0}));
}

// A parent with translation and scale, a child rotated 90° about z: the child's vertex (1,0,0)
// is rotated to (0,1,0), scaled by 2 and moved by (10,0,0).
TEST(GltfReader, NodeHierarchyTransforms) {
  Gltf g = triangle();
  const float h = std::sqrt(0.5f);
  g.doc["nodes"] = {{{"translation", {10, 0, 0}}, {"scale", {2, 2, 2}}, {"children", {1}}},
                    {{"rotation", {0, 0, h, h}}, {"mesh", 0}}};
  const MeshFile m = read(g);
  const Vec3 v = m.mesh->positions[1];
  EXPECT_NEAR(v.x, 10, 1e-5);
  EXPECT_NEAR(v.y, 2, 1e-5);
  EXPECT_NEAR(v.z, 0, 1e-5);
}

// Normals go by the inverse transpose of the node's transform, so that they stay
// perpendicular to the surface: a triangle in the plane x + y = 1 with normal (1, 1, 0),
// stretched by 2 along x, lies in x/2 + y = 1, whose normal is (1/2, 1, 0).
TEST(GltfReader, NodeTransformsTakeNormalsByTheInverseTranspose) {
  Gltf g;
  const int p = g.positions({1, 0, 0, 0, 1, 0, 1, 0, 1});
  const float h = std::sqrt(0.5f);
  const int n = g.add(bytesOf<float>({h, h, 0, h, h, 0, h, h, 0}), "VEC3", 5126, 3);
  g.singleMesh({{"attributes", {{"POSITION", p}, {"NORMAL", n}}}},
               {{"scale", {2, 1, 1}}, {"translation", {0, 0, 3}}});
  const MeshFile m = read(g);
  const TriangleMesh& t = *m.mesh;
  ASSERT_EQ(t.normals.size(), 3u);
  const Vec3 face = normalize(cross(t.positions[t.indices[1]] - t.positions[t.indices[0]],
                                    t.positions[t.indices[2]] - t.positions[t.indices[0]]));
  for (const Vec3& normal : t.normals) {
    const Vec3 u = normalize(normal);
    EXPECT_NEAR(u.x, 1 / std::sqrt(5.0f), 1e-6);
    EXPECT_NEAR(u.y, 2 / std::sqrt(5.0f), 1e-6);
    EXPECT_NEAR(u.z, 0, 1e-6);
    EXPECT_NEAR(std::abs(dot(u, face)), 1, 1e-6);  // perpendicular to the moved triangle
  }
}

// A mirroring node keeps the triangles' front side (glTF: clockwise under a negative
// determinant), as TriangleMesh::apply does.
TEST(GltfReader, MirroredNodesKeepTheFrontSide) {
  Gltf g = triangle();
  g.doc["nodes"][0]["scale"] = {-1, 1, 1};
  const MeshFile m = read(g);
  const TriangleMesh& t = *m.mesh;
  const Vec3 p0 = t.positions[t.indices[0]], p1 = t.positions[t.indices[1]],
             p2 = t.positions[t.indices[2]];
  EXPECT_GT(cross(p1 - p0, p2 - p0).z, 0);
}

TEST(GltfReader, ColumnMajorMatrix) {
  Gltf g = triangle();
  g.doc["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1};
  EXPECT_EQ(read(g).mesh->positions[0], Vec3(5, 6, 7));
}

TEST(GltfReader, MeshPlacedTwiceIsCopied) {
  Gltf g = triangle();
  g.doc["nodes"] = {{{"mesh", 0}}, {{"mesh", 0}, {"translation", {0, 0, 3}}}};
  g.doc["scenes"][0]["nodes"] = {0, 1};
  const MeshFile m = read(g);
  ASSERT_EQ(m.mesh->triangleCount(), 2u);
  EXPECT_EQ(m.mesh->positions[3], Vec3(0, 0, 3));
}

TEST(GltfReader, StripsAndFans) {
  for (int mode : {5, 6}) {
    Gltf g;
    const int p = g.positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0});
    g.singleMesh({{"attributes", {{"POSITION", p}}}, {"mode", mode}});
    const MeshFile m = read(g);
    ASSERT_EQ(m.mesh->triangleCount(), 3u) << mode;
    if (mode == 5)  // (0 1 2), (2 1 3) flipped to keep the winding, (2 3 4)
      EXPECT_EQ(m.mesh->indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3, 2, 3, 4}));
    else
      EXPECT_EQ(m.mesh->indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
  }
}

TEST(GltfReader, PointsAndLinesAreSkippedWithAWarning) {
  Gltf g = triangle();
  const int p = g.positions({0, 0, 0, 1, 1, 1});
  g.doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", p}}}, {"mode", 1}});
  const MeshFile m = read(g);
  EXPECT_EQ(m.mesh->triangleCount(), 1u);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("1 point or line"), std::string::npos);
}

// The binary container: a 12-byte header, a JSON chunk and a BIN chunk, each padded to 4 bytes.
TEST(GltfReader, BinaryGlb) {
  Gltf g = triangle();
  json d = g.doc;
  d["buffers"] = {{{"byteLength", g.buffer.size()}}};
  std::string text = d.dump();
  while (text.size() % 4) text += ' ';
  std::string bin = g.buffer;
  while (bin.size() % 4) bin += '\0';
  auto u32 = [](uint32_t v) { return bytesOf<uint32_t>({v}); };
  const std::string glb = "glTF" + u32(2) + u32(uint32_t(12 + 8 + text.size() + 8 + bin.size())) +
                          u32(uint32_t(text.size())) + "JSON" + text + u32(uint32_t(bin.size())) +
                          std::string("BIN\0", 4) + bin;
  const MeshFile m = readMeshFile(writeTemp("tri.glb", glb));
  EXPECT_EQ(m.mesh->triangleCount(), 1u);
  EXPECT_EQ(m.mesh->positions[2], Vec3(0, 1, 0));
  EXPECT_NE(errorOf(writeTemp("short.glb", glb.substr(0, 30))), "");
}

TEST(GltfReader, ExternalBufferFile) {
  Gltf g = triangle();
  writeTemp("tri.bin", g.buffer);
  json d = g.doc;
  d["buffers"] = {{{"byteLength", g.buffer.size()}, {"uri", "tri.bin"}}};
  EXPECT_EQ(readMeshFile(writeTemp("external.gltf", d.dump())).mesh->triangleCount(), 1u);

  // A buffer file larger than the memory limit is not read at all.
  try {
    readMeshFile(writeTemp("external.gltf", d.dump()), 16);
    ADD_FAILURE() << "read past the limit";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than the memory limit"), std::string::npos)
        << e.what();
  }

  d["buffers"][0]["uri"] = "missing.bin";
  EXPECT_NE(errorOf(writeTemp("missing.gltf", d.dump())), "");
  // A device as a buffer would never end: refused, not read.
  d["buffers"][0]["uri"] = "/dev/zero";
  EXPECT_NE(errorOf(writeTemp("device.gltf", d.dump())), "");
}

// Every malformed file is an InputError naming the file and what is wrong.
TEST(GltfReader, MalformedFilesNameTheProblem) {
  auto expect = [](Gltf g, const std::string& fragment) {
    const std::string e = errorOf(g);
    EXPECT_NE(e.find("bad.gltf"), std::string::npos) << e;
    EXPECT_NE(e.find(fragment), std::string::npos) << "expected '" << fragment << "' in: " << e;
  };
  {
    Gltf g;
    const int p = g.positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
    g.singleMesh({{"attributes", {{"POSITION", p}}}, {"indices", g.indices16({0, 1, 3})}});
    expect(g, "index 2 is 3, but the primitive has 3 vertices");
  }
  // The triangle with one edit: (JSON pointer, new value, expected message fragment).
  const std::tuple<const char*, json, const char*> edits[] = {
      {"/accessors/0/count", 4, "4 elements from byte 0 do not fit in buffer view 0 of 36 bytes"},
      {"/accessors/0/count", 0x7fffffffffffffff, "do not fit in buffer view"},
      {"/accessors/0/type", "VEC2", "expected type VEC3, found VEC2"},
      {"/bufferViews/0/byteStride", 4, "stride 4 is smaller than the 12 bytes"},
      {"/bufferViews/0/byteLength", 1000, "lie outside buffer 0"},
      {"/nodes",
       {{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}},
       "node 0 appears twice in the node tree"},
      {"/nodes/0/children", {7}, "refers to node 7, but the file has 1"},
      {"/nodes/0/scale", {0, 0, 0}, "contains no triangles"},
      {"/meshes/0/primitives/0/attributes", {{"NORMAL", 0}}, "has no POSITION"},
      {"/meshes/0/primitives/0/material", 2, "refers to material 2, but the file has 0"},
      {"/extensionsRequired", {"KHR_draco_mesh_compression"}, "KHR_draco_mesh_compression"},
      {"/nodes/0/matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 2}, "is not affine"},
  };
  for (const auto& [pointer, value, fragment] : edits) {
    Gltf g = triangle();
    g.doc[json::json_pointer(pointer)] = value;
    expect(g, fragment);
  }
  {
    Gltf g;
    const int p = g.positions({0, 0, 0, NAN, 0, 0, 0, 1, 0});
    g.singleMesh({{"attributes", {{"POSITION", p}}}});
    expect(g, "vertex 1 has a non-finite coordinate");
  }
  EXPECT_NE(errorOf(writeTemp("bad.gltf", "{\"asset\": {\"version\": \"2.0\"")), "");
  EXPECT_NE(errorOf(writeTemp("bad.gltf", std::string("\x00\xff\x13garbage", 10))), "");
}

// A small file may place one mesh many times: past the memory limit it is refused up front.
TEST(GltfReader, PlacementsBeyondTheMemoryLimitAreRefused) {
  Gltf g = triangle();
  g.doc["nodes"] = json::array();
  g.doc["scenes"][0]["nodes"] = json::array();
  for (int i = 0; i < 1000; ++i) {
    g.doc["nodes"].push_back({{"mesh", 0}});
    g.doc["scenes"][0]["nodes"].push_back(i);
  }
  EXPECT_EQ(read(g).mesh->triangleCount(), 1000u);
  try {
    read(g, 10000);
    ADD_FAILURE() << "not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos) << e.what();
  }
}

// The same geometry through glTF and through OBJ gives the same triangles.
TEST(GltfReader, AgreesWithTheObjReader) {
  const MeshFile obj = readMeshFile(fs::path(KOUSEN_SOURCE_DIR) / "scenes/models/cornell_box.obj");
  Gltf g;
  std::string xyz, idx;
  for (const Vec3& p : obj.mesh->positions) xyz += bytesOf<float>({p.x, p.y, p.z});
  for (uint32_t i : obj.mesh->indices) idx += bytesOf<uint32_t>({i});
  const int p = g.add(xyz, "VEC3", 5126, obj.mesh->positions.size());
  const int i = g.add(idx, "SCALAR", 5125, obj.mesh->indices.size());
  g.singleMesh({{"attributes", {{"POSITION", p}}}, {"indices", i}});
  const MeshFile m = read(g);
  EXPECT_EQ(m.mesh->positions, obj.mesh->positions);
  EXPECT_EQ(m.mesh->indices, obj.mesh->indices);
}

}  // namespace
}  // namespace kousen
