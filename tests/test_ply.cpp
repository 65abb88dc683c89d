#include <gtest/gtest.h>

#include <bit>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "kousen/scene/ply_reader.h"
#include "kousen/util/error.h"
#include "test_util.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;

fs::path writeTemp(const std::string& name, const std::string& bytes) {
  return test::writeTemp("ply-tests", name, bytes);
}

std::string errorOf(const std::string& name, const std::string& bytes) {
  try {
    readPly(writeTemp(name, bytes));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

template <class T>
std::string bytesOf(T v, bool bigEndian) {
  std::string s(sizeof(T), '\0');
  std::memcpy(s.data(), &v, sizeof(T));
  if (bigEndian == (std::endian::native == std::endian::little)) std::reverse(s.begin(), s.end());
  return s;
}

const char* kAsciiQuad =
    "ply\nformat ascii 1.0\ncomment a unit quad\nelement vertex 4\n"
    "property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
    "property float nz\nproperty float u\nproperty float v\nproperty uchar red\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0 0 0 1 0 0 255\n1 0 0 0 0 1 1 0 255\n1 1 0 0 0 1 1 1 255\n0 1 0 0 0 1 0 1 255\n"
    "4 0 1 2 3\n";

TEST(PlyReader, AsciiWithNormalsUvsAndExtraProperties) {
  const MeshFile m = readPly(writeTemp("quad.ply", kAsciiQuad));
  ASSERT_EQ(m.mesh->triangleCount(), 2u);  // the quad fanned: (0 1 2), (0 2 3)
  EXPECT_EQ(m.mesh->indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  ASSERT_EQ(m.mesh->normals.size(), 4u);
  EXPECT_EQ(m.mesh->normals[2], Vec3(0, 0, 1));
  ASSERT_EQ(m.mesh->uvs.size(), 4u);
  EXPECT_EQ(m.mesh->uvs[2].x, 1.0f);
  EXPECT_EQ(m.mesh->positions[3], Vec3(0, 1, 0));
}

// The same triangle pair in both binary byte orders, with a double, a short and an extra
// element to skip.
std::string binaryPly(bool big) {
  std::string s = std::string("ply\nformat ") +
                  (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement vertex 4\nproperty double x\nproperty float y\nproperty float z\n"
                  "property short flags\nelement extra 2\nproperty list uchar float junk\n"
                  "element face 2\nproperty uchar kind\nproperty list uchar uint vertex_indices\n"
                  "end_header\n";
  const float ys[4] = {0, 0, 1, 1}, xs[4] = {0, 1, 1, 0};
  for (int i = 0; i < 4; ++i)
    s += bytesOf(double(xs[i]), big) + bytesOf(ys[i], big) + bytesOf(0.5f, big) +
         bytesOf(int16_t(7), big);
  for (int i = 0; i < 2; ++i)
    s += bytesOf(uint8_t(2), big) + bytesOf(1.0f, big) + bytesOf(2.0f, big);
  s += bytesOf(uint8_t(9), big) + bytesOf(uint8_t(3), big) + bytesOf(0u, big) + bytesOf(1u, big) +
       bytesOf(2u, big);
  s += bytesOf(uint8_t(9), big) + bytesOf(uint8_t(3), big) + bytesOf(0u, big) + bytesOf(2u, big) +
       bytesOf(3u, big);
  return s;
}

TEST(PlyReader, BinaryLittleAndBigEndianAgree) {
  const MeshFile le = readPly(writeTemp("le.ply", binaryPly(false)));
  const MeshFile be = readPly(writeTemp("be.ply", binaryPly(true)));
  EXPECT_EQ(le.mesh->indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(le.mesh->indices, be.mesh->indices);
  EXPECT_EQ(le.mesh->positions, be.mesh->positions);
  EXPECT_EQ(le.mesh->positions[2], Vec3(1, 1, 0.5f));
  EXPECT_TRUE(le.mesh->normals.empty());
}

TEST(PlyReader, TriangleStripsAlternateWindingRestartAndDropRepeats) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\n"
      "property float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 2 0\n1 2 0\n";
  // 0 1 2 3 → (0 1 2), (2 1 3); restart; 4 4 5 3 → (4 4 5) repeats, (4 5 3) is odd: (5 4 3).
  const MeshFile m = readPly(writeTemp("strip.ply", header + "9 0 1 2 3 -1 4 4 5 3\n"));
  EXPECT_EQ(m.mesh->indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3, 5, 4, 3}));
}

TEST(PlyReader, BinaryStripsWithUnsignedIndicesRestartAtTheirLargestValue) {
  // The same strip as above, as `list uchar uint`: the restart −1 is stored as 2³² − 1.
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 6\nproperty float x\n"
      "property float y\nproperty float z\nelement tristrips 1\n"
      "property list uchar uint vertex_indices\nend_header\n";
  const float xy[6][2] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {0, 2}, {1, 2}};
  for (const auto& v : xy) s += bytesOf(v[0], false) + bytesOf(v[1], false) + bytesOf(0.0f, false);
  s += bytesOf(uint8_t(9), false);
  for (uint32_t i : {0u, 1u, 2u, 3u, 0xFFFFFFFFu, 4u, 4u, 5u, 3u}) s += bytesOf(i, false);
  const MeshFile m = readPly(writeTemp("strip-uint.ply", s));
  EXPECT_EQ(m.mesh->indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3, 5, 4, 3}));
  // In a face, 2³² − 1 is no restart but an index past the vertices: an error naming it.
  std::string face = s;
  face.replace(face.find("element tristrips 1"), 19, "element face 1");
  EXPECT_THROW(readPly(writeTemp("face-uint.ply", face)), InputError);
}

TEST(PlyReader, MalformedFilesAreErrorsNamingThePlace) {
  EXPECT_NE(errorOf("magic.ply", "plyx\n").find("not a PLY file"), std::string::npos);
  EXPECT_NE(
      errorOf("noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\n").find("no 'end_header'"),
      std::string::npos);
  const std::string truncated = binaryPly(false).substr(0, binaryPly(false).size() - 5);
  EXPECT_NE(errorOf("trunc.ply", truncated).find("truncated"), std::string::npos);
  std::string huge = kAsciiQuad;
  huge.replace(huge.find("vertex 4"), 8, "vertex 4000000000000");
  const std::string hugeError = errorOf("huge.ply", huge);
  EXPECT_NE(hugeError.find("huge.ply:4: element 'vertex' claims"), std::string::npos) << hugeError;
  std::string range = kAsciiQuad;
  range.replace(range.find("4 0 1 2 3"), 9, "4 0 1 2 9");
  EXPECT_NE(errorOf("range.ply", range).find("refers to vertex 9, but the file has 4"),
            std::string::npos);
  std::string nan = kAsciiQuad;
  nan.replace(nan.find("1 1 0 0 0 1 1 1"), 5, "1 x 0");
  EXPECT_NE(errorOf("nan.ply", nan).find("expected a number"), std::string::npos);
  EXPECT_NE(
      errorOf("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n")
          .find("type.ply:4: bad property"),
      std::string::npos);
  EXPECT_THROW(readPly(fs::temp_directory_path()), InputError);
  EXPECT_THROW(readPly("/no/such/mesh.ply"), InputError);
}

TEST(PlyReader, ElementsWithoutPropertiesTakeNoTimeWhateverTheirCount) {
  // Found by fuzzing: a property-less element claiming 2^64 − 1 entries once made the reader
  // loop over them all (it passed the size check, each entry taking no bytes).
  std::string quad = kAsciiQuad;
  quad.insert(quad.find("element face"), "element junk 18446744073709551615\n");
  const auto start = std::chrono::steady_clock::now();
  const MeshFile m = readPly(writeTemp("junk.ply", quad));
  EXPECT_EQ(m.mesh->triangleCount(), 2u);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

TEST(PlyReader, SharedDataMeshes) {
  for (const char* name : {"igea.ply", "xyzrgb-dragon-100k.ply"}) {
    const fs::path file = fs::path(KOUSEN_SHARED_DIR) / "data/meshes" / name;
    if (!fs::exists(file)) GTEST_SKIP() << "../shared/data is not present";
    const MeshFile m = readPly(file);
    EXPECT_GT(m.mesh->triangleCount(), 50000u) << name;
  }
}

}  // namespace
}  // namespace kousen
