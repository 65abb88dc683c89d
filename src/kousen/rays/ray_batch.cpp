#include "kousen/rays/ray_batch.h"

#include <cmath>
#include <numbers>

#include "kousen/geometry/spawn.h"
#include "kousen/math/hash.h"
#include "kousen/sampling/warp.h"
#include "kousen/util/parallel.h"

namespace kousen {

namespace {

bool finite(const RayRecord& r) {
  return std::isfinite(r.ox) && std::isfinite(r.oy) && std::isfinite(r.oz) && std::isfinite(r.dx) &&
         std::isfinite(r.dy) && std::isfinite(r.dz) && std::isfinite(r.tmin) && !std::isnan(r.tmax);
}

// Our rays start at t = 0: a ray with another tmin (rays.md allows a negative one, which takes
// in what lies behind the origin) is moved to start there, and the answer's t is shifted back.
// A ray whose moved origin overflows misses, as any ray with an infinite component does.
Ray toRay(const RayRecord& r) {
  const Vec3 o{r.ox, r.oy, r.oz}, d{r.dx, r.dy, r.dz};
  if (r.tmin != 0) return {o + d * r.tmin, d, r.tmax - r.tmin};
  return {o, d, r.tmax};
}

}  // namespace

std::vector<HitRecord> traceBatch(const MeshShape& mesh, const std::vector<RayRecord>& rays,
                                  bool occlusion, int threads) {
  std::vector<HitRecord> hits;
  traceBatch(mesh, rays, occlusion, threads, hits);
  return hits;
}

void traceBatch(const MeshShape& mesh, const std::vector<RayRecord>& rays, bool occlusion,
                int threads, std::vector<HitRecord>& hits) {
  hits.resize(rays.size());
  parallelFor(rays.size(), 1024, threads, [&](size_t begin, size_t end) {
    for (size_t i = begin; i != end; ++i) {
      HitRecord& h = hits[i];
      h = {kInfinity, kMissPrim, 0, 0};
      const RayRecord& r = rays[i];
      if (!finite(r) || !(r.tmax > r.tmin)) continue;
      const Ray ray = toRay(r);
      if (occlusion) {
        if (mesh.occluded(ray)) h = {0, kOccludedPrim, 0, 0};
      } else if (auto sh = mesh.intersect(ray)) {
        h = {sh->t + r.tmin, sh->index, sh->u, sh->v};
      }
    }
  });
}

std::vector<RayRecord> makeBatch(const MeshShape& mesh, BatchKind kind, size_t count,
                                 uint64_t seed) {
  const Bounds3 box = mesh.bounds();
  const Vec3 centre = (box.lo + box.hi) * 0.5f, extent = box.hi - box.lo;
  const float radius = 0.5f * length(extent);
  auto uniform = [&](size_t i, int dim) {
    return toUnitFloat(hashCombine(hashCombine(seed, i), uint64_t(dim)));
  };
  std::vector<RayRecord> rays;
  rays.reserve(count);
  auto push = [&](const Vec3& o, const Vec3& d, float tmax) {
    rays.push_back({o.x, o.y, o.z, 0, d.x, d.y, d.z, tmax});
  };
  if (kind == BatchKind::kRandom) {
    for (size_t i = 0; i < count; ++i) {
      const Vec3 o =
          centre + (Vec3{uniform(i, 0), uniform(i, 1), uniform(i, 2)} - Vec3{0.5f}) * extent * 1.2f;
      const float z = 1 - 2 * uniform(i, 3), phi = 2 * std::numbers::pi_v<float> * uniform(i, 4);
      const float s = std::sqrt(std::max(0.0f, 1 - z * z));
      push(o, {s * std::cos(phi), s * std::sin(phi), z}, kInfinity);
    }
    return rays;
  }
  // A camera 2.5 radii away, from above and to the side, seeing the whole box.
  const Vec3 eye = centre + normalize(Vec3{1, 0.6f, 1.4f}) * (2.5f * radius);
  const Vec3 w = normalize(centre - eye), u = normalize(cross(w, Vec3{0, 1, 0})), v = cross(u, w);
  const size_t side = size_t(std::ceil(std::sqrt(double(count))));
  const float half = std::tan(std::asin(1 / 2.5f)) * 1.05f;
  // Pixel centres first; later passes (for bounces, when too few rays hit) jitter.
  auto primary = [&](size_t i, size_t pass = 0) {
    const size_t key = i + pass * side * side;
    const float jx = pass ? uniform(key, 7) : 0.5f, jy = pass ? uniform(key, 8) : 0.5f;
    const float x = (float(i % side) + jx) / float(side) * 2 - 1;
    const float y = 1 - (float(i / side) + jy) / float(side) * 2;
    return Ray{eye, normalize(w + u * (x * half) + v * (y * half)), kInfinity};
  };
  if (kind == BatchKind::kPrimary) {
    for (size_t i = 0; i < count; ++i) {
      const Ray r = primary(i);
      push(r.o, r.d, kInfinity);
    }
    return rays;
  }
  // Bounces and shadow rays start where primary rays hit: walk the camera grid (over again,
  // with fresh jitter, if too few hit) until `count` are made.
  const Vec3 light = centre + Vec3{0.3f, 1.5f, 0.2f} * (2 * radius);
  for (size_t i = 0, pass = 0; rays.size() < count && pass < 64; ++i) {
    if (i == side * side) i = 0, ++pass;
    const Ray r = primary(i, pass);
    const auto hit = mesh.intersect(r);
    if (!hit) continue;
    SurfaceInteraction si = mesh.surface(r, *hit, false);
    si.ng = faceForward(si.ng, -r.d);
    if (kind == BatchKind::kShadow) {
      const Ray s = spawnRayTo(si, light);
      push(s.o, s.d, s.tMax);
      continue;
    }
    // Cosine-distributed about the (front-facing) normal.
    const size_t key = i + pass * side * side;
    const Vec3 d = cosineHemisphere(si.ng, {uniform(key, 5), uniform(key, 6)});
    const Ray s = spawnRay(si, d);
    push(s.o, s.d, kInfinity);
  }
  return rays;
}

}  // namespace kousen
