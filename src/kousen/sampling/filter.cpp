#include "kousen/sampling/filter.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace kousen {

namespace {
constexpr int kBins = 1024;
}

float PixelFilter::usualRadius(Kind kind) {
  switch (kind) {
    case Kind::kBox:
      return 0.5f;
    case Kind::kTent:
      return 1;
    case Kind::kGaussian:
      return 1.5f;
    case Kind::kMitchell:
      return 2;
  }
  return 0.5f;
}

float PixelFilter::evaluate1D(float x) const {
  const float a = std::abs(x);
  if (a > radius_) return 0;
  switch (kind_) {
    case Kind::kBox:
      return 1;
    case Kind::kTent:
      return radius_ - a;
    case Kind::kGaussian: {
      // σ = radius/3, shifted to reach 0 at the radius.
      const float s2 = 2 * (radius_ / 3) * (radius_ / 3);
      return std::exp(-a * a / s2) - std::exp(-radius_ * radius_ / s2);
    }
    case Kind::kMitchell: {  // Mitchell–Netravali with B = C = 1/3, scaled to the radius
      const float t = 2 * a / radius_;
      constexpr float B = 1.0f / 3, C = 1.0f / 3;
      if (t < 1)
        return ((12 - 9 * B - 6 * C) * t * t * t + (-18 + 12 * B + 6 * C) * t * t + (6 - 2 * B)) /
               6;
      return ((-B - 6 * C) * t * t * t + (6 * B + 30 * C) * t * t + (-12 * B - 48 * C) * t +
              (8 * B + 24 * C)) /
             6;
    }
  }
  return 0;
}

PixelFilter::PixelFilter(Kind kind, float radius) : kind_(kind), radius_(radius) {
  if (isPixelBox()) return;
  // Tabulate |f₁| by bins (midpoint values), for sampling by the inverse of its CDF.
  double absSum = 0, sum = 0;
  std::vector<float> cdf(kBins);
  for (int i = 0; i < kBins; ++i) {
    const float x = -radius_ + (i + 0.5f) * (2 * radius_ / kBins);
    const double f = evaluate1D(x);
    absSum += std::abs(f);
    sum += f;
    cdf[i] = float(absSum);
  }
  for (float& c : cdf) c = float(c / absSum);
  cdf.back() = 1;
  cdf_ = GuidedCdf(std::move(cdf));
  weightScale_ = float(absSum / sum);
}

float PixelFilter::sample1D(float u, float* sign) const {
  const int bin = int(cdf_.find(u));
  const float lo = cdf_.lower(bin), hi = cdf_[bin];
  const float within = hi > lo ? (u - lo) / (hi - lo) : 0.5f;
  const float x = -radius_ + (bin + within) * (2 * radius_ / kBins);
  *sign = evaluate1D(-radius_ + (bin + 0.5f) * (2 * radius_ / kBins)) < 0 ? -1.0f : 1.0f;
  return x;
}

PixelFilter::Sample PixelFilter::sample(const Vec2& u) const {
  if (isPixelBox()) return {{u.x - 0.5f, u.y - 0.5f}, 1};
  float sx = 1, sy = 1;
  const Vec2 offset{sample1D(u.x, &sx), sample1D(u.y, &sy)};
  return {offset, sx * sy * weightScale_ * weightScale_};
}

}  // namespace kousen
