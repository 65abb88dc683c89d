#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "kousen/scene/mesh_file.h"
#include "kousen/scene/obj_reader.h"
#include "kousen/util/error.h"
#include "test_util.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;

fs::path writeTemp(const std::string& name, const std::string& bytes) {
  return test::writeTemp("obj-tests", name, bytes);
}

// The positions of triangle t's corners, in order.
std::vector<Vec3> corners(const MeshFile& obj, size_t t) {
  const auto& m = *obj.mesh;
  return {m.positions[m.indices[3 * t]], m.positions[m.indices[3 * t + 1]],
          m.positions[m.indices[3 * t + 2]]};
}

TEST(ObjReader, QuadIsFannedIntoTwoTrianglesWithSharedVertices) {
  const MeshFile obj =
      readObj(writeTemp("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"));
  ASSERT_EQ(obj.mesh->triangleCount(), 2u);
  EXPECT_EQ(corners(obj, 0), (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}));
  EXPECT_EQ(corners(obj, 1), (std::vector<Vec3>{{0, 0, 0}, {1, 1, 0}, {0, 1, 0}}));
  EXPECT_EQ(obj.mesh->positions.size(), 4u);
  EXPECT_TRUE(obj.mesh->normals.empty());
  EXPECT_TRUE(obj.mesh->uvs.empty());
  EXPECT_EQ(obj.triangleMaterial, (std::vector<int>{-1, -1}));
}

TEST(ObjReader, PolygonsAreFannedFromTheirFirstVertex) {
  const MeshFile obj = readObj(
      writeTemp("pentagon.obj", "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 3 0\nv -1 1 0\nf 1 2 3 4 5\n"));
  ASSERT_EQ(obj.mesh->triangleCount(), 3u);
  // (v0, vk, vk+1) for k = 1, 2, 3: the face order rays.md's prim indices count in.
  EXPECT_EQ(corners(obj, 0), (std::vector<Vec3>{{0, 0, 0}, {2, 0, 0}, {3, 1, 0}}));
  EXPECT_EQ(corners(obj, 1), (std::vector<Vec3>{{0, 0, 0}, {3, 1, 0}, {1, 3, 0}}));
  EXPECT_EQ(corners(obj, 2), (std::vector<Vec3>{{0, 0, 0}, {1, 3, 0}, {-1, 1, 0}}));
}

TEST(ObjReader, MirroringTransformKeepsFaceNormalsOutward) {
  MeshFile obj = readObj(writeTemp("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));  // +z
  obj.mesh->apply(Transform::scale({1, 1, -1}));  // mirrored: the outside is now −z
  Triangle tri(obj.mesh, 0);
  const Ray ray{{0.2f, 0.2f, -1}, {0, 0, 1}};
  const auto si = tri.surface(ray, *tri.intersect(ray), true);
  EXPECT_NEAR(si.ng.z, -1, 1e-6);
}

TEST(ObjReader, NegativeIndicesCountBackFromTheLastVertexSoFar) {
  // −1 is the latest vertex defined before the face, whatever follows: read as absolute
  // indices (or counted from the file's end) every face below would change.
  const MeshFile obj = readObj(
      writeTemp("neg.obj",
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 0 0\nv 6 0 0\nv 7 0 1\nf -3 -2 -1\n"
                "f 1 -5 -1\nv 9 9 9\n"));
  ASSERT_EQ(obj.mesh->triangleCount(), 3u);
  EXPECT_EQ(corners(obj, 0), (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(corners(obj, 1), (std::vector<Vec3>{{5, 0, 0}, {6, 0, 0}, {7, 0, 1}}));
  EXPECT_EQ(corners(obj, 2), (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {7, 0, 1}}));
}

TEST(ObjReader, NormalsAreUsedOnlyWhenEveryFaceHasThem) {
  // One face with normals, one without: interpolating for some faces and not others would
  // need a normal the file does not give, so the mesh is shaded by its face normals throughout.
  const MeshFile mixed = readObj(writeTemp(
      "mixed.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1 3 4\n"));
  EXPECT_EQ(mixed.mesh->triangleCount(), 2u);
  EXPECT_TRUE(mixed.mesh->normals.empty());
  const MeshFile all = readObj(writeTemp(
      "all.obj",
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n"));
  EXPECT_EQ(all.mesh->normals.size(), all.mesh->positions.size());
}

TEST(ObjReader, NormalsAndUvsFollowTheirOwnIndices) {
  const MeshFile obj = readObj(
      writeTemp("nuv.obj",
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvt 0.5 0.25\nvt 1 1\nf 1/1/1 2/2/1 3/1/1\n"));
  ASSERT_EQ(obj.mesh->normals.size(), 3u);
  ASSERT_EQ(obj.mesh->uvs.size(), 3u);
  EXPECT_EQ(obj.mesh->normals[0], Vec3(0, 0, 1));
  EXPECT_EQ(obj.mesh->uvs[obj.mesh->indices[1]].x, 1.0f);
}

// A folder of parts (the benchmark's dining room is one) is one mesh: the parts in file-name
// order, each one's vertices and materials renumbered after the ones before, files of other
// kinds ignored; normals kept only if every part has them.
TEST(MeshFolder, PartsJoinInNameOrderRenumbered) {
  const auto part = [](const std::string& folder, const std::string& name,
                       const std::string& text) { test::writeTemp(folder, name, text); };
  part("folder-a", "b.obj",
       "mtllib b.mtl\nv 5 0 0\nv 6 0 0\nv 5 1 0\nvn 0 0 1\nusemtl red\nf 1//1 2//1 3//1\n");
  part("folder-a", "b.mtl", "newmtl red\nKd 1 0 0\n");
  part("folder-a", "a.obj",
       "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n"
       "usemtl blue\nf 1//1 2//1 3//1 4//1\n");
  part("folder-a", "a.mtl", "newmtl blue\nKd 0 0 1\n");
  part("folder-a", "notes.txt", "not a mesh");
  const MeshFile both = readMeshFile(test::tempDir("folder-a"));
  ASSERT_EQ(both.mesh->triangleCount(), 3u);
  EXPECT_EQ(both.mesh->positions[both.mesh->indices[0]], Vec3(0, 0, 0));  // a.obj first
  EXPECT_EQ(both.mesh->positions[both.mesh->indices[6]], Vec3(5, 0, 0));  // then b.obj's
  EXPECT_EQ(both.mesh->positions[both.mesh->indices[8]], Vec3(5, 1, 0));
  ASSERT_EQ(both.materials.size(), 2u);
  EXPECT_EQ(both.triangleMaterial, (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(both.materials[1].diffuse, Rgb(1, 0, 0));
  EXPECT_EQ(both.mesh->normals.size(), both.mesh->positions.size());
  // A third part without normals: none are kept (geometric normals throughout).
  part("folder-a", "c.obj", "v 9 0 0\nv 9 1 0\nv 9 0 1\nf 1 2 3\n");
  const MeshFile three = readMeshFile(test::tempDir("folder-a"));
  EXPECT_EQ(three.mesh->triangleCount(), 4u);
  EXPECT_TRUE(three.mesh->normals.empty());
  EXPECT_THROW(readMeshFile(test::tempDir("folder-empty")), InputError);
}

TEST(ObjReader, MaterialsComeFromTheMtl) {
  writeTemp("m.mtl", "newmtl shiny\nKd 0.5 0.25 1\nKs 0.1 0.2 0.3\nNs 50\nd 0.75\n");
  const MeshFile obj = readObj(
      writeTemp("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl shiny\nf 1 2 3\n"));
  ASSERT_EQ(obj.materials.size(), 1u);
  EXPECT_EQ(obj.triangleMaterial, (std::vector<int>{0}));
  EXPECT_EQ(obj.materials[0].diffuse, Rgb(0.5f, 0.25f, 1));
  EXPECT_EQ(obj.materials[0].specular, Rgb(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(obj.materials[0].shininess, 50);
  EXPECT_FLOAT_EQ(obj.materials[0].transparency.r, 0.25f);
}

TEST(ObjReader, ErrorsNameTheFile) {
  EXPECT_THROW(readObj("/no/such/file.obj"), InputError);
  EXPECT_THROW(readObj(fs::temp_directory_path()), InputError);
  EXPECT_THROW(readObj(writeTemp("empty.obj", "# nothing\n")), InputError);
  try {
    readObj(writeTemp("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"));
    ADD_FAILURE() << "out-of-range index accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("range.obj"), std::string::npos) << e.what();
  }
}

TEST(ObjReader, TheShippedCornellBox) {
  const MeshFile obj = readObj(KOUSEN_SOURCE_DIR "/scenes/models/cornell_box.obj");
  EXPECT_EQ(obj.mesh->triangleCount(), 36u);  // 18 quads
  EXPECT_EQ(obj.materials.size(), 5u);
}

TEST(ObjReader, TheStanfordBunnyFromSharedData) {
  const fs::path bunny = KOUSEN_SHARED_DIR "/data/meshes/stanford-bunny.obj";
  if (!fs::exists(bunny)) GTEST_SKIP() << "../shared/data is not present";
  const MeshFile obj = readObj(bunny);
  EXPECT_GT(obj.mesh->triangleCount(), 60000u);
}

}  // namespace
}  // namespace kousen
