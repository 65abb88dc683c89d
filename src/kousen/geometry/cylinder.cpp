#include "kousen/geometry/cylinder.h"

#include <algorithm>
#include <cmath>

#include "kousen/math/float_bits.h"

namespace kousen {

std::optional<ShapeHit> Cylinder::intersect(const Ray& ray, float tMin) const {
  const RayD r(ray);
  const double A = r.dx * r.dx + r.dy * r.dy;
  if (A == 0) return std::nullopt;  // along the axis
  const double B = r.ox * r.dx + r.oy * r.dy;
  const double C = r.ox * r.ox + r.oy * r.oy - double(radius) * radius;
  const double disc = B * B - A * C;
  if (disc < 0) return std::nullopt;
  const double q = -B - std::copysign(std::sqrt(disc), B);
  double t0 = q / A, t1 = q != 0 ? C / q : t0;
  if (t0 > t1) std::swap(t0, t1);
  for (const double t : {t0, t1}) {
    if (!(t > tMin) || !(t < ray.tMax)) continue;
    const double z = r.oz + t * r.dz;
    if (z < zMin || z > zMax) continue;
    if (phiMax < kTwoPi && phiOf(r.ox + t * r.dx, r.oy + t * r.dy) > phiMax) continue;
    return ShapeHit{float(t)};
  }
  return std::nullopt;
}

SurfaceInteraction Cylinder::surface(const Ray& ray, const ShapeHit& hit, bool uv) const {
  const RayD r(ray);
  double x = r.ox + hit.t * r.dx, y = r.oy + hit.t * r.dy;
  const double z = std::clamp(r.oz + hit.t * r.dz, double(zMin), double(zMax));
  const double s = radius / std::hypot(x, y);  // back onto the surface
  x *= s, y *= s;
  SurfaceInteraction si;
  si.p = {float(x), float(y), float(z)};
  si.pError = gamma(3) * abs(si.p);
  si.ng = si.ns = normalize(Vec3{float(x), float(y), 0});
  if (uv) si.uv = {float(phiOf(x, y) / phiMax), float((z - zMin) / (double(zMax) - zMin))};
  return si;
}

AreaSample Cylinder::sampleArea(uint32_t, const Vec2& u) const {
  const float z = zMin + u.x * (zMax - zMin), phi = u.y * phiMax;
  const Vec3 n{std::cos(phi), std::sin(phi), 0};
  return {{radius * n.x, radius * n.y, z}, n, (zMax - zMin) * radius * phiMax};
}

float Cylinder::areaScale(uint32_t, const Transform& toWorld) const {
  const Vec3 x = toWorld.vector({1, 0, 0}), y = toWorld.vector({0, 1, 0}),
             z = toWorld.vector({0, 0, 1});
  const float lx = length(x), lz = length(z);
  constexpr float kTolerance = 1e-5f;
  const bool even =
      std::abs(length(y) - lx) <= kTolerance * lx && std::abs(dot(x, y)) <= kTolerance * lx * lx &&
      std::abs(dot(x, z)) <= kTolerance * lx * lz && std::abs(dot(y, z)) <= kTolerance * lx * lz;
  return even ? lx * lz : 0;
}

}  // namespace kousen
