#include "kousen/geometry/box.h"

#include <algorithm>
#include <cmath>

#include "kousen/math/float_bits.h"

namespace kousen {

std::optional<ShapeHit> Box::intersect(const Ray& ray, float tMin) const {
  const RayD r(ray);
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
  const RayD r(ray);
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
