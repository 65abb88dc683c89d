#pragma once
// Microfacet distributions of normals, isotropic with width α, in the local frame (z the
// macro-surface normal), with Smith's height-correlated masking-shadowing and sampling of the
// normals visible from a direction:
//   GGX (Trowbridge–Reitz): Walter et al. 2007; visible normals as Heitz 2018.
//   Beckmann: Walter et al. 2007; visible normals as Heitz & d'Eon 2014 (the stretched
//   configuration's slopes drawn by inverting their marginal, then unstretched).
// GGX's tails are long (a highlight glows around its core); Beckmann's fall off as a Gaussian.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kousen/math/vec.h"

namespace kousen {

enum class Distribution { kGgx, kBeckmann };

class Microfacet {
 public:
  Microfacet(Distribution kind, float alpha) : kind_(kind), a_(alpha), a2_(alpha * alpha) {}

  // D(h): density of microfacet normals per unit projected area. Written with tan²θ (from the
  // x, y components) so that narrow lobes keep their precision near the pole.
  float d(const Vec3& h) const {
    if (h.z <= 0) return 0;
    const float c2 = h.z * h.z, tan2 = (h.x * h.x + h.y * h.y) / c2;
    if (kind_ == Distribution::kBeckmann)
      return std::exp(-tan2 / a2_) / (std::numbers::pi_v<float> * a2_ * c2 * c2);
    const float e = 1 + tan2 / a2_;
    return 1 / (std::numbers::pi_v<float> * a2_ * c2 * c2 * e * e);
  }

  // Smith's Λ(w): the microsurface area seen from w that is masked, relative to its shadow.
  float lambda(const Vec3& w) const {
    const float c2 = w.z * w.z;
    if (c2 <= 0) return 1e30f;
    const float tan2 = std::max(0.0f, 1 - c2) / c2;
    if (kind_ == Distribution::kBeckmann) {
      if (tan2 == 0) return 0;
      const float a = 1 / (a_ * std::sqrt(tan2));  // cot θ / α
      return 0.5f * (std::erf(a) - 1) +
             std::exp(-a * a) / (2 * a * std::sqrt(std::numbers::pi_v<float>));
    }
    return 0.5f * (std::sqrt(1 + a2_ * tan2) - 1);
  }
  float g1(const Vec3& w) const { return 1 / (1 + lambda(w)); }
  float g(const Vec3& wo, const Vec3& wi) const { return 1 / (1 + lambda(wo) + lambda(wi)); }

  // Density of the normals visible from wo (wo.z > 0): G1(wo)·max(0, wo·h)·D(h)/wo.z.
  float visibleD(const Vec3& wo, const Vec3& h) const {
    return g1(wo) * std::max(0.0f, dot(wo, h)) * d(h) / wo.z;
  }

  // A normal drawn from visibleD(wo, ·).
  Vec3 sampleVisible(const Vec3& wo, const Vec2& u) const {
    return kind_ == Distribution::kBeckmann ? sampleVisibleBeckmann(wo, u)
                                            : sampleVisibleGgx(wo, u);
  }

  Distribution kind() const { return kind_; }

 private:
  // The visible half of the stretched hemisphere sampled as a disc warped towards the view,
  // then unstretched.
  Vec3 sampleVisibleGgx(const Vec3& wo, const Vec2& u) const {
    const Vec3 v = normalize(Vec3{a_ * wo.x, a_ * wo.y, wo.z});
    const float len2 = v.x * v.x + v.y * v.y;
    const Vec3 t1 = len2 > 0 ? Vec3{-v.y, v.x, 0} / std::sqrt(len2) : Vec3{1, 0, 0};
    const Vec3 t2 = cross(v, t1);
    const float r = std::sqrt(u.x), phi = 2 * std::numbers::pi_v<float> * u.y;
    const float p1 = r * std::cos(phi), s = 0.5f * (1 + v.z);
    const float p2 = (1 - s) * std::sqrt(std::max(0.0f, 1 - p1 * p1)) + s * r * std::sin(phi);
    const Vec3 nh = t1 * p1 + t2 * p2 + v * std::sqrt(std::max(0.0f, 1 - p1 * p1 - p2 * p2));
    return normalize(Vec3{a_ * nh.x, a_ * nh.y, std::max(1e-7f, nh.z)});
  }
  Vec3 sampleVisibleBeckmann(const Vec3& wo, const Vec2& u) const;

  Distribution kind_;
  float a_, a2_;
};

}  // namespace kousen
