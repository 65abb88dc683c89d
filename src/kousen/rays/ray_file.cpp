#include "kousen/rays/ray_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "kousen/util/atomic_file.h"
#include "kousen/util/error.h"

namespace kousen {

namespace {

template <class Record>
std::vector<Record> readRecords(const std::filesystem::path& path, const char magic[8]) {
  checkReadableFile(path, "ray batch");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const uint64_t size = uint64_t(in.tellg());
  in.seekg(0);
  char head[8] = {};
  uint64_t count = 0;
  in.read(head, 8);
  in.read(reinterpret_cast<char*>(&count), 8);
  if (!in || std::memcmp(head, magic, 8) != 0)
    throw InputError(fmt::format("{}: not a {:.8} file (bad magic)", path.string(), magic));
  if (count != (size - 16) / sizeof(Record) || (size - 16) % sizeof(Record) != 0)
    throw InputError(fmt::format("{}: claims {} records, but its {} bytes hold {}", path.string(),
                                 count, size, (size - 16) / sizeof(Record)));
  std::vector<Record> records(count);
  in.read(reinterpret_cast<char*>(records.data()), std::streamsize(count * sizeof(Record)));
  if (!in) throw InputError(fmt::format("{}: truncated", path.string()));
  return records;
}

template <class Record>
void writeRecords(const std::filesystem::path& path, const char magic[8],
                  const std::vector<Record>& records) {
  replaceAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    const uint64_t count = records.size();
    out.write(magic, 8);
    out.write(reinterpret_cast<const char*>(&count), 8);
    out.write(reinterpret_cast<const char*>(records.data()),
              std::streamsize(count * sizeof(Record)));
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("{}: write failed", path.string()));
  });
}

}  // namespace

std::vector<RayRecord> readRays(const std::filesystem::path& path) {
  return readRecords<RayRecord>(path, "RAYS0001");
}
void writeRays(const std::filesystem::path& path, const std::vector<RayRecord>& rays) {
  writeRecords(path, "RAYS0001", rays);
}
std::vector<HitRecord> readHits(const std::filesystem::path& path) {
  return readRecords<HitRecord>(path, "HITS0001");
}
void writeHits(const std::filesystem::path& path, const std::vector<HitRecord>& hits) {
  writeRecords(path, "HITS0001", hits);
}

bool hitsAgree(const HitRecord& a, const HitRecord& b) {
  const bool aHit = a.prim != kMissPrim, bHit = b.prim != kMissPrim;
  if (aHit != bHit) return false;
  if (!aHit) return true;
  if ((a.prim == kOccludedPrim) != (b.prim == kOccludedPrim)) return false;
  return a.prim == kOccludedPrim ||
         std::abs(a.t - b.t) <= 1e-4f * std::max(std::abs(a.t), std::abs(b.t));
}

}  // namespace kousen
