#include "kousen/geometry/disk.h"

#include <cmath>

#include "kousen/math/float_bits.h"

namespace kousen {

std::optional<ShapeHit> Disk::intersect(const Ray& ray, float tMin) const {
  const RayD r(ray);
  if (r.dz == 0) return std::nullopt;
  const double t = (height - r.oz) / r.dz;
  if (!(t > tMin) || !(t < ray.tMax)) return std::nullopt;
  const double x = r.ox + t * r.dx, y = r.oy + t * r.dy, rho2 = x * x + y * y;
  if (rho2 > double(radius) * radius || rho2 < double(innerRadius) * innerRadius)
    return std::nullopt;
  if (phiMax < kTwoPi && phiOf(x, y) > phiMax) return std::nullopt;
  return ShapeHit{float(t)};
}

SurfaceInteraction Disk::surface(const Ray& ray, const ShapeHit& hit, bool uv) const {
  const RayD r(ray);
  const double x = r.ox + hit.t * r.dx, y = r.oy + hit.t * r.dy;
  SurfaceInteraction si;
  si.p = {float(x), float(y), height};
  si.pError = gamma(3) * Vec3{std::abs(si.p.x), std::abs(si.p.y), 0};
  si.ng = si.ns = {0, 0, 1};
  if (uv)
    si.uv = {float(phiOf(x, y) / phiMax),
             float((radius - std::hypot(x, y)) / (double(radius) - innerRadius))};
  return si;
}

AreaSample Disk::sampleArea(uint32_t, const Vec2& u) const {
  const float r2 = innerRadius * innerRadius, R2 = radius * radius;
  const float rho = std::sqrt(r2 + u.x * (R2 - r2)), phi = u.y * phiMax;
  return {{rho * std::cos(phi), rho * std::sin(phi), height}, {0, 0, 1}, 0.5f * phiMax * (R2 - r2)};
}

}  // namespace kousen
