#pragma once

#include <numbers>

#include "kousen/math/vec.h"

namespace kousen {

// (cos 2πu, sin 2πu) for u in [0, 1), to within 2e-7, without libm's range reduction (which
// the path tracer paid at every bounce): u·4 splits into a quarter turn k and the angle x
// inside it, centred on [−π/4, π/4] where Taylor series of degree 9 and 8 are exact to 3e-8;
// then the rotation by π/4 + k·π/2, chosen from a table rather than by branches.
inline Vec2 cosSinTurn(float u) {
  const float q = u * 4;
  const int k = int(q);
  const float x = (q - float(k) - 0.5f) * (std::numbers::pi_v<float> / 2), x2 = x * x;
  const float s =
      x * (1 + x2 * (-1 / 6.0f + x2 * (1 / 120.0f + x2 * (-1 / 5040.0f + x2 * (1 / 362880.0f)))));
  const float c = 1 + x2 * (-0.5f + x2 * (1 / 24.0f + x2 * (-1 / 720.0f + x2 * (1 / 40320.0f))));
  const float h = std::numbers::sqrt2_v<float> / 2, cc = h * (c - s), ss = h * (c + s);
  const float w[4] = {cc, ss, -cc, -ss};  // cos and sin of π/4 + x, and their negatives
  return {w[(4 - k) & 3], w[(5 - k) & 3]};
}

}  // namespace kousen
