#pragma once

#include <cmath>

#include "kousen/math/vec.h"

namespace kousen {

// An orthonormal basis (s, t, n) around a unit vector n, built without branches on n's direction
// (Duff et al. 2017): local coordinates have z along n.
struct Frame {
  Vec3 s, t, n;

  static Frame fromZ(const Vec3& n) {
    const float sign = std::copysign(1.0f, n.z), p = -1 / (sign + n.z), q = n.x * n.y * p;
    return {{1 + sign * n.x * n.x * p, sign * q, -sign * n.x}, {q, sign + n.y * n.y * p, -n.y}, n};
  }
  Vec3 toLocal(const Vec3& w) const { return {dot(w, s), dot(w, t), dot(w, n)}; }
  Vec3 fromLocal(const Vec3& w) const { return s * w.x + t * w.y + n * w.z; }
};

}  // namespace kousen
