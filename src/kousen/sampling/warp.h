#pragma once
// Directions drawn from simple lobes about an axis, for the integrators.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kousen/math/cos_sin.h"
#include "kousen/math/frame.h"
#include "kousen/math/vec.h"

namespace kousen {

// The direction with polar angle θ (cos θ given) and azimuth φ about the unit axis `a`.
inline Vec3 aboutAxis(const Vec3& a, float cosTheta, float phi) {
  const float sinTheta = std::sqrt(std::max(0.0f, 1 - cosTheta * cosTheta));
  return normalize(
      Frame::fromZ(a).fromLocal({sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta}));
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
