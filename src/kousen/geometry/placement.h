#pragma once
// What a shape placed by an affine transform needs (instances, and the quadrics and boxes defined
// in their own object space): its box in the scene, its surface brought back from object space,
// and how the transform stretches areas.

#include <cmath>
#include <numbers>

#include "kousen/geometry/bounds.h"
#include "kousen/geometry/shape.h"
#include "kousen/math/transform.h"

namespace kousen {

// The box around the transformed corners of `box`, widened by the rounding of the transform (a
// hit must not fall just outside it) and by `pad`.
Bounds3 boundsUnder(const Transform& toWorld, const Bounds3& box, float pad = 0);

// An object-space surface point in the scene: the point with its error bound carried through,
// the normals by the inverse transpose (outside stays outside, mirrors included) and
// normalized, ns kept in ng's hemisphere.
SurfaceInteraction surfaceUnder(const Transform& toWorld, const SurfaceInteraction& local);

// The ray in object space: t is the same in both, as the direction is not normalized.
inline Ray rayUnder(const Transform& toLocal, const Ray& r) {
  return {toLocal.point(r.o), toLocal.vector(r.d), r.tMax, r.time};
}

// How much the transform scales areas of a flat patch with unit normal n.
float areaScaleUnder(const Transform& toWorld, const Vec3& n);

// What the object-space shapes (geometry/cylinder.h, disk.h, box.h) solve in: double precision,
// so that a ray leaving the surface (its origin pushed off it, geometry/spawn.h) finds its start
// behind it, up to the rounding of the transform to object space, which their tMin covers.
struct RayD {
  double ox, oy, oz, dx, dy, dz;
  explicit RayD(const Ray& r) : ox(r.o.x), oy(r.o.y), oz(r.o.z), dx(r.d.x), dy(r.d.y), dz(r.d.z) {}
};
inline constexpr double kTwoPi = 2 * std::numbers::pi;
// The angle of (x, y) around the z axis, in [0, 2π).
inline double phiOf(double x, double y) {
  const double phi = std::atan2(y, x);
  return phi < 0 ? phi + kTwoPi : phi;
}

// A shape defined in its own object space (Cylinder, Disk, Box: pbrt's quadrics and Mitsuba's
// cube), placed in the scene by an affine transform. `Local` answers in object space:
// intersect (hits past a tMin), surface, bounds, and for light sampling parts, sampleArea and
// areaScale (how the transform stretches a part's area; 0 when it does not stretch it evenly, and
// the part is then not sampled).
template <class Local>
class Placed final : public Shape {
 public:
  Placed(const Local& local, const Transform& toWorld)
      : local_(local), toWorld_(toWorld), toLocal_(toWorld.inverse()) {}

  std::optional<ShapeHit> intersect(const Ray& ray) const override {
    // The origin in object space is known to within `error`: a root closer than that along
    // the ray may be the surface the ray starts from (pbrt-v4's rule for transformed rays).
    Vec3 error;
    const Ray local{toLocal_.point(ray.o, Vec3{0.0f}, &error), toLocal_.vector(ray.d), ray.tMax,
                    ray.time};
    return local_.intersect(local, 2 * dot(abs(local.d), error) / dot(local.d, local.d));
  }
  SurfaceInteraction surface(const Ray& ray, const ShapeHit& hit, bool uv) const override {
    return surfaceUnder(toWorld_, local_.surface(rayUnder(toLocal_, ray), hit, uv));
  }
  Bounds3 bounds() const override { return boundsUnder(toWorld_, local_.bounds()); }
  uint32_t sampledParts() const override { return Local::kParts; }
  AreaSample sampleArea(uint32_t part, const Vec2& u) const override {
    const AreaSample a = local_.sampleArea(part, u);
    return {toWorld_.point(a.p), normalize(toWorld_.normal(a.n)),
            a.area * local_.areaScale(part, toWorld_)};
  }

  const Local& local() const { return local_; }

 private:
  Local local_;
  Transform toWorld_, toLocal_;
};

}  // namespace kousen
