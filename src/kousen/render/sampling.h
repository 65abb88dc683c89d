#pragma once
// Directions drawn from simple lobes about an axis, for the integrators.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kousen/math/frame.h"
#include "kousen/math/vec.h"

namespace kousen {

// The direction with polar angle θ (cos θ given) and azimuth φ about the unit axis `a`.
inline Vec3 aboutAxis(const Vec3& a, float cosTheta, float phi) {
  const float sinTheta = std::sqrt(std::max(0.0f, 1 - cosTheta * cosTheta));
  return normalize(
      Frame::fromZ(a).fromLocal({sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta}));
}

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

// Cosine-weighted over the hemisphere about z: pdf cos θ / π (sin² θ = u.x).
inline Vec3 cosineHemisphere(const Vec2& u) {
  const float sinTheta = std::sqrt(u.x);
  const Vec2 phi = cosSinTurn(u.y);
  return {sinTheta * phi.x, sinTheta * phi.y, std::sqrt(std::max(0.0f, 1 - u.x))};
}

// The same about the unit axis n.
inline Vec3 cosineHemisphere(const Vec3& n, const Vec2& u) {
  return normalize(Frame::fromZ(n).fromLocal(cosineHemisphere(u)));
}

// The Phong lobe cosⁿ α about `axis` (normalized: pdf (n + 1)/(2π)·cosⁿ α): glossy reflection
// and blurry refraction. Roughness r ∈ (0, 1] gives n = 2/r² − 2 (r → 0 is the mirror).
inline Vec3 cosinePowerLobe(const Vec3& axis, float exponent, const Vec2& u) {
  return aboutAxis(axis, std::pow(u.x, 1 / (exponent + 1)), 2 * std::numbers::pi_v<float> * u.y);
}

inline float roughnessToExponent(float roughness) {
  return 2 / std::max(roughness * roughness, 1e-6f) - 2;
}

}  // namespace kousen
