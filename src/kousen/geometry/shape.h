#pragma once
// A shape answers the lecture's three questions: does a ray hit it, where, and what is the
// normal there. The first two are `intersect` (cheap, called for every candidate); the third is
// `surface` (called once, for the nearest hit only).

#include <array>
#include <cstdint>
#include <optional>

#include "kousen/geometry/bounds.h"
#include "kousen/geometry/ray.h"

namespace kousen {

// The minimum a closest-hit search keeps per candidate: the ray parameter and two
// shape-specific coordinates (barycentric u, v for triangles).
struct ShapeHit {
  float t;
  float u = 0, v = 0;
  uint32_t index = 0;  // which part of the shape was hit (the triangle of a mesh)
};

// Everything shading needs about the visible point.
struct SurfaceInteraction {
  Vec3 p;       // hit point
  Vec3 pError;  // per-axis bound on the absolute error of p (see geometry/spawn.h)
  Vec3 ng;      // unit geometric normal, outward for closed shapes
  Vec3 ns;      // unit shading normal, in ng's hemisphere
  Vec2 uv;
  float time = 0;  // of the ray that found it: rays spawned here see the scene at that moment
};

// A sphere's centre and radius: light sampling draws directions from the cone a sphere
// subtends instead of points of its area.
struct Spherical {
  Vec3 center;
  float radius;
};

// A point on a surface drawn uniformly by area (for light sampling): its unit geometric normal,
// and the area it was drawn from.
struct AreaSample {
  Vec3 p, n;
  float area = 0;
};

class Shape {
 public:
  virtual ~Shape() = default;
  // The nearest hit with 0 < t < ray.tMax, if any.
  virtual std::optional<ShapeHit> intersect(const Ray& ray) const = 0;
  // Whether anything of the shape lies in (0, ray.tMax): may stop at the first hit found.
  virtual bool occluded(const Ray& ray) const { return bool(intersect(ray)); }
  // `uv` says whether the texture coordinates are needed (a texture reads them): a sphere's
  // cost an arc tangent and an arc cosine, which most materials would throw away.
  virtual SurfaceInteraction surface(const Ray& ray, const ShapeHit& hit, bool uv) const = 0;
  // Infinite for unbounded shapes (planes).
  virtual Bounds3 bounds() const = 0;

  // For shapes that can emit light: how many parts they are sampled by (a mesh's triangles),
  // and a point of part `part` uniformly by area from u ∈ [0,1)², with its unit geometric
  // normal and the part's area. Shapes that cannot be sampled have no parts.
  virtual uint32_t sampledParts() const { return 0; }
  virtual AreaSample sampleArea(uint32_t /*part*/, const Vec2& /*u*/) const { return {}; }
  // The vertices of part `part` when it is a flat triangle (which light sampling can then
  // sample by solid angle).
  virtual std::optional<std::array<Vec3, 3>> triangle(uint32_t /*part*/) const {
    return std::nullopt;
  }
  // The centre and radius of part `part` when it is a sphere.
  virtual std::optional<Spherical> spherical(uint32_t /*part*/) const { return std::nullopt; }
};

}  // namespace kousen
