#include "kousen/geometry/quadrics.h"

#include <algorithm>
#include <cmath>

#include "kousen/math/float_bits.h"

namespace kousen {

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// The angle of (x, y) around the z axis, in [0, 2π).
double phiOf(double x, double y) {
  const double phi = std::atan2(y, x);
  return phi < 0 ? phi + kTwoPi : phi;
}

struct DRay {
  double ox, oy, oz, dx, dy, dz;
  explicit DRay(const Ray& r) : ox(r.o.x), oy(r.o.y), oz(r.o.z), dx(r.d.x), dy(r.d.y), dz(r.d.z) {}
};

}  // namespace

std::optional<ShapeHit> Cylinder::intersect(const Ray& ray, float tMin) const {
  const DRay r(ray);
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
  const DRay r(ray);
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

std::optional<ShapeHit> Disk::intersect(const Ray& ray, float tMin) const {
  const DRay r(ray);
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
  const DRay r(ray);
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

std::optional<ShapeHit> Box::intersect(const Ray& ray, float tMin) const {
  const DRay r(ray);
  const double o[3] = {r.ox, r.oy, r.oz}, d[3] = {r.dx, r.dy, r.dz};
  double tNear = -INFINITY, tFar = INFINITY;
  uint32_t nearFace = 0, farFace = 0;
  for (int a = 0; a < 3; ++a) {
    const double lo = box.lo[a], hi = box.hi[a];
    if (d[a] == 0) {
      if (o[a] < lo || o[a] > hi) return std::nullopt;
      continue;
    }
    double t0 = (lo - o[a]) / d[a], t1 = (hi - o[a]) / d[a];
    uint32_t f0 = 2 * a, f1 = 2 * a + 1;
    if (t0 > t1) std::swap(t0, t1), std::swap(f0, f1);
    if (t0 > tNear) tNear = t0, nearFace = f0;
    if (t1 < tFar) tFar = t1, farFace = f1;
  }
  if (tNear > tFar) return std::nullopt;
  // From outside the near face; from inside (or a ray leaving through it) the far one.
  const bool fromOutside = tNear > tMin;
  const double t = fromOutside ? tNear : tFar;
  if (!(t > tMin) || !(t < ray.tMax)) return std::nullopt;
  return ShapeHit{float(t), 0, 0, fromOutside ? nearFace : farFace};
}

SurfaceInteraction Box::surface(const Ray& ray, const ShapeHit& hit, bool uv) const {
  const DRay r(ray);
  const int axis = int(hit.index / 2);
  const bool high = hit.index % 2;
  const double p[3] = {r.ox + hit.t * r.dx, r.oy + hit.t * r.dy, r.oz + hit.t * r.dz};
  SurfaceInteraction si;
  for (int a = 0; a < 3; ++a) si.p[a] = std::clamp(float(p[a]), box.lo[a], box.hi[a]);
  si.p[axis] = high ? box.hi[axis] : box.lo[axis];  // exactly on the face
  si.pError = gamma(3) * abs(si.p);
  si.pError[axis] = 0;
  si.ng[axis] = high ? 1.0f : -1.0f;
  si.ns = si.ng;
  if (uv) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    si.uv = {(si.p[a] - box.lo[a]) / (box.hi[a] - box.lo[a]),
             (si.p[b] - box.lo[b]) / (box.hi[b] - box.lo[b])};
  }
  return si;
}

AreaSample Box::sampleArea(uint32_t face, const Vec2& u) const {
  const int axis = int(face / 2), a = (axis + 1) % 3, b = (axis + 2) % 3;
  AreaSample s;
  s.p[axis] = face % 2 ? box.hi[axis] : box.lo[axis];
  s.p[a] = box.lo[a] + u.x * (box.hi[a] - box.lo[a]);
  s.p[b] = box.lo[b] + u.y * (box.hi[b] - box.lo[b]);
  s.n[axis] = face % 2 ? 1.0f : -1.0f;
  s.area = (box.hi[a] - box.lo[a]) * (box.hi[b] - box.lo[b]);
  return s;
}

float Box::areaScale(uint32_t face, const Transform& toWorld) const {
  Vec3 n;
  n[int(face / 2)] = 1;
  return areaScaleUnder(toWorld, n);
}

}  // namespace kousen
