#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "kousen/geometry/sphere_mesh.h"
#include "kousen/rays/ray_batch.h"
#include "kousen/util/error.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) { return fs::temp_directory_path() / name; }

TEST(RayBatch, FilesRoundTripAndBadFilesAreInputErrors) {
  const std::vector<RayRecord> rays = {{1, 2, 3, 0, 0, 0, -1, kInfinity},
                                       {0, 0, 0, 0.5f, 1, 0, 0, 9}};
  writeRays(temp("kousen.rays"), rays);
  const auto back = readRays(temp("kousen.rays"));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(std::memcmp(back.data(), rays.data(), sizeof(RayRecord) * 2), 0);
  EXPECT_EQ(fs::file_size(temp("kousen.rays")), 16u + 2 * 32);

  std::ofstream(temp("kousen-bad.rays"), std::ios::binary) << "RAYS0002" << std::string(8, '\0');
  EXPECT_THROW(readRays(temp("kousen-bad.rays")), InputError);
  // A header claiming a billion rays over a 64-byte body: refused before allocating.
  std::string lie = "RAYS0001";
  const uint64_t claimed = 1'000'000'000;
  lie.append(reinterpret_cast<const char*>(&claimed), 8).append(64, '\0');
  std::ofstream(temp("kousen-lie.rays"), std::ios::binary) << lie;
  try {
    readRays(temp("kousen-lie.rays"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("claims 1000000000 records"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(readHits(temp("kousen.rays")), InputError);  // a rays file is not a hits file
}

TEST(RayBatch, TracesClosestHitsOcclusionTminAndNonFiniteRays) {
  const MeshShape sphere(makeSphereMesh({0, 0, 0}, 1, 5000));
  const float nan = std::nanf("");
  const std::vector<RayRecord> rays = {
      {0, 0, 5, 0, 0, 0, -1, kInfinity},     // hits the near side at t ≈ 4
      {0, 0, 5, 4.5f, 0, 0, -1, kInfinity},  // starts past it: the far side, t ≈ 6
      {0, 0, 5, 0, 0, 0, -1, 3},             // stops short
      {0, 3, 5, 0, 0, 0, -1, kInfinity},     // passes above
      {nan, 0, 5, 0, 0, 0, -1, kInfinity},   // NaN origin
      {0, 0, 5, 0, kInfinity, 0, -1, kInfinity},
      {0, 0, 5, 2, 0, 0, -1, 1},  // empty interval
      // rays.md counts hits in (tmin, tmax), so a negative tmin takes in what lies behind the
      // origin: from the centre, the back of the sphere at t ≈ -1.
      {0, 0, 0, -2, 0, 0, -1, kInfinity},
      {0, 0, 0, -0.5f, 0, 0, -1, kInfinity},       // the back is behind tmin: the front, t ≈ 1
      {0, 0, 5, -kInfinity, 0, 0, -1, kInfinity},  // an infinite component: a miss
  };
  const auto hits = traceBatch(sphere, rays, false, 2);
  EXPECT_NEAR(hits[0].t, 4, 1e-2);
  EXPECT_LT(hits[0].prim, sphere.mesh().triangleCount());
  EXPECT_NEAR(hits[1].t, 6, 1e-2);
  EXPECT_NEAR(hits[7].t, -1, 1e-2);
  EXPECT_NEAR(hits[8].t, 1, 1e-2);
  for (int i : {2, 3, 4, 5, 6, 9}) {
    EXPECT_EQ(hits[i].prim, kMissPrim) << i;
    EXPECT_TRUE(std::isinf(hits[i].t)) << i;
  }
  const auto occ = traceBatch(sphere, rays, true, 1);
  EXPECT_EQ(occ[0].prim, kOccludedPrim);
  EXPECT_EQ(occ[0].t, 0);
  EXPECT_EQ(occ[2].prim, kMissPrim);
  EXPECT_EQ(occ[7].prim, kOccludedPrim);
  EXPECT_EQ(occ[9].prim, kMissPrim);
  // Occluded only behind the origin: the segment (-2, -0.5) crosses the sphere's back.
  EXPECT_EQ(traceBatch(sphere, {{0, 0, 0, -2, 0, 0, 1, -0.5f}}, true, 1)[0].prim, kOccludedPrim);
  EXPECT_TRUE(hitsAgree(hits[0], {hits[0].t * (1 + 5e-5f), 0, 0, 0}));  // another prim, same t
  EXPECT_FALSE(hitsAgree(hits[0], {hits[0].t * 1.001f, hits[0].prim, 0, 0}));
  EXPECT_FALSE(hitsAgree(hits[0], hits[3]));
}

TEST(RayBatch, GeneratedBatchesHaveTheirKindsProperties) {
  const MeshShape sphere(makeSphereMesh({1, 2, 3}, 2, 5000));
  for (BatchKind kind :
       {BatchKind::kPrimary, BatchKind::kDiffuse, BatchKind::kRandom, BatchKind::kShadow}) {
    const auto rays = makeBatch(sphere, kind, 4000, 7);
    ASSERT_EQ(rays.size(), 4000u);
    EXPECT_EQ(
        std::memcmp(rays.data(), makeBatch(sphere, kind, 4000, 7).data(), 4000 * sizeof(RayRecord)),
        0)
        << "not reproducible";
    const auto hits = traceBatch(sphere, rays, kind == BatchKind::kShadow, 2);
    size_t hit = 0;
    for (const HitRecord& h : hits) hit += h.prim != kMissPrim;
    if (kind == BatchKind::kDiffuse) {
      EXPECT_EQ(hit, 0u) << "bounces off a convex sphere escape";
    } else if (kind == BatchKind::kPrimary) {
      EXPECT_GT(hit, 400u);
    } else if (kind == BatchKind::kShadow) {
      EXPECT_GT(hit, 100u);  // the far side is in shadow
    }
  }
}

}  // namespace
}  // namespace kousen
