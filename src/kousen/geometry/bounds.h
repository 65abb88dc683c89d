#pragma once

#include "kousen/geometry/ray.h"

namespace kousen {

// Axis-aligned box; the default is empty (min > max) so that unions start from it.
struct Bounds3 {
  Vec3 lo{kInfinity}, hi{-kInfinity};

  static Bounds3 infinite() { return {Vec3{-kInfinity}, Vec3{kInfinity}}; }
  void extend(const Vec3& p) { lo = min(lo, p), hi = max(hi, p); }
  bool isBounded() const { return isFinite(lo) && isFinite(hi); }
  bool contains(const Vec3& p) const {
    return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
  }
};

}  // namespace kousen
