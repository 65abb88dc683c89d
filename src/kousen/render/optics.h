#pragma once

#include <cmath>
#include <optional>

#include "kousen/math/vec.h"

namespace kousen {

// The lecture's refraction: D2 = r·D + (w − k)·N with r = n1/n2, w = −(D·N)·r and
// k = √(1 + (w − r)(w + r)); D and N unit, N facing the incoming ray (D·N ≤ 0). Nothing when
// the root is imaginary: total internal reflection.
inline std::optional<Vec3> refract(const Vec3& D, const Vec3& N, float r) {
  const float w = -dot(D, N) * r;
  const float k2 = 1 + (w - r) * (w + r);
  if (k2 < 0) return std::nullopt;
  return r * D + (w - std::sqrt(k2)) * N;
}

}  // namespace kousen
