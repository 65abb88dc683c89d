#pragma once
// Spawning secondary rays without self-intersection. Instead of a fixed epsilon (which fails
// for scenes much smaller or larger than it), the origin is pushed along the normal just past
// the bound on the hit point's rounding error, then rounded away from the surface (the method
// of pbrt, 3rd ed., sec. 3.9). The offset scales with the coordinates, so it is the same
// relative nudge at 1e-3 and at 1e4.

#include "kousen/geometry/shape.h"
#include "kousen/math/float_bits.h"

namespace kousen {

inline Vec3 offsetRayOrigin(const Vec3& p, const Vec3& pError, const Vec3& n, const Vec3& w) {
  const float d = dot(abs(n), pError);
  Vec3 offset = n * d;
  if (dot(w, n) < 0) offset = -offset;
  Vec3 po = p + offset;
  for (int i = 0; i < 3; ++i) {
    if (offset[i] > 0)
      po[i] = nextFloatUp(po[i]);
    else if (offset[i] < 0)
      po[i] = nextFloatDown(po[i]);
  }
  return po;
}

inline Ray spawnRay(const SurfaceInteraction& si, const Vec3& d) {
  return {offsetRayOrigin(si.p, si.pError, si.ng, d), d, kInfinity, si.time};
}

// A segment towards `target` (a point light), stopping just short of it.
inline Ray spawnRayTo(const SurfaceInteraction& si, const Vec3& target) {
  const Vec3 o = offsetRayOrigin(si.p, si.pError, si.ng, target - si.p);
  return {o, target - o, 1 - gamma(4), si.time};
}

}  // namespace kousen
