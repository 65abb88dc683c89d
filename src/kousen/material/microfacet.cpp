#include "kousen/material/microfacet.h"

namespace kousen {

namespace {

constexpr double kSqrtPi = 1.7724538509055160273;

// erf⁻¹(y) for y in (−1, 1): Winitzki's closed-form estimate, then Newton's method on erf.
double erfInverse(double y) {
  y = std::clamp(y, -1 + 1e-15, 1 - 1e-15);
  constexpr double a = 0.147, b = 2 / (std::numbers::pi * a);
  const double l = std::log(1 - y * y), c = b + 0.5 * l;
  double x = std::copysign(std::sqrt(std::sqrt(c * c - l / a) - c), y);
  for (int i = 0; i < 3; ++i) x -= (std::erf(x) - y) / (2 / kSqrtPi * std::exp(-x * x));
  return x;
}

// The slope x̃ of a visible facet of the standard Beckmann surface (α = 1) seen at cot θ = μ
// from the x̃ axis, with probability ∝ max(0, μ − x̃)·exp(−x̃²): its CDF
//   C(x) ∝ μ·(√π/2)·(1 + erf x) + exp(−x²)/2,
// rising on (−∞, μ], inverted by Newton's method kept inside a bracket.
double visibleSlope(double mu, double u) {
  const auto integral = [mu](double x) {
    return mu * (kSqrtPi / 2) * (1 + std::erf(x)) + std::exp(-x * x) / 2;
  };
  double lo = -8, hi = std::min(mu, 8.0);  // beyond ±8 lies less than 1e-27 of the mass
  const double target = u * integral(hi);
  double x = std::clamp(erfInverse(2 * u - 1), lo, hi);  // exact as μ → ∞ (normal view)
  for (int i = 0; i < 40 && hi - lo > 1e-12; ++i) {
    const double f = integral(x) - target;
    if (f == 0) break;
    (f < 0 ? lo : hi) = x;
    const double step = x - f / ((mu - x) * std::exp(-x * x));
    x = step > lo && step < hi ? step : 0.5 * (lo + hi);
  }
  return x;
}

}  // namespace

Vec3 Microfacet::sampleVisibleBeckmann(const Vec3& wo, const Vec2& u) const {
  // The view in the stretched configuration, where α = 1, turned about z onto the x axis.
  const Vec3 v = normalize(Vec3{a_ * wo.x, a_ * wo.y, wo.z});
  const double sinTheta = std::sqrt(double(v.x) * v.x + double(v.y) * v.y);
  const double cosPhi = sinTheta > 0 ? v.x / sinTheta : 1,
               sinPhi = sinTheta > 0 ? v.y / sinTheta : 0;
  const double mu = sinTheta > 0 ? v.z / sinTheta : 1e30;
  const double sx = visibleSlope(mu, u.x), sy = erfInverse(2 * double(u.y) - 1);
  // Turned back and unstretched; the normal of the slope (x̃, ỹ) is (−x̃, −ỹ, 1).
  const double x = (cosPhi * sx - sinPhi * sy) * a_, y = (sinPhi * sx + cosPhi * sy) * a_;
  return normalize(Vec3{float(-x), float(-y), 1});
}

}  // namespace kousen
