#pragma once

#include <limits>

#include "kousen/math/vec.h"

namespace kousen {

inline constexpr float kInfinity = std::numeric_limits<float>::infinity();

// P = o + d·t for t in (0, tMax). The direction need not be unit length: t is measured in units
// of |d|, as in the lecture's P = E + D·t.
struct Ray {
  Vec3 o, d;
  float tMax = kInfinity;
  float time = 0;  // within the shutter interval: where moving objects are (motion blur)

  Vec3 at(float t) const { return o + d * t; }
};

}  // namespace kousen
