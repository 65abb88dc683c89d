#pragma once
// The ray batch and hit record files of ../shared/formats/rays.md, for handing the very same
// rays to Kousen and to another tracer and comparing the answers ray by ray.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace kousen {

struct RayRecord {
  float ox, oy, oz, tmin, dx, dy, dz, tmax;
};

struct HitRecord {
  float t;
  uint32_t prim;
  float u, v;
};

inline constexpr uint32_t kMissPrim = 0xFFFFFFFF;
inline constexpr uint32_t kOccludedPrim = 0xFFFFFFFE;

// Throw InputError naming the file on a bad magic, a count the file cannot hold, or a short
// file; std::runtime_error when writing fails. Writes are atomic.
std::vector<RayRecord> readRays(const std::filesystem::path& path);
void writeRays(const std::filesystem::path& path, const std::vector<RayRecord>& rays);
std::vector<HitRecord> readHits(const std::filesystem::path& path);
void writeHits(const std::filesystem::path& path, const std::vector<HitRecord>& hits);

// Two answers agree when both miss (or are clear), both are occluded, or both hit with t equal
// to a relative 1e-4 (rays.md).
bool hitsAgree(const HitRecord& a, const HitRecord& b);

}  // namespace kousen
