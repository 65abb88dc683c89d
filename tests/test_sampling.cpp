// The direction samplers against their densities by a chi-square test (as pbrt and Mitsuba
// test theirs): equal-probability bins in the polar and azimuthal angles, counts compared with
// what the density predicts.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "kousen/sampling/sampler.h"
#include "kousen/sampling/warp.h"

namespace kousen {
namespace {

constexpr double kPi = std::numbers::pi;

// χ² of counts against equal expectations.
double chiSquare(const std::vector<int>& counts, int total) {
  const double expected = double(total) / double(counts.size());
  double x2 = 0;
  for (int c : counts) x2 += (c - expected) * (c - expected) / expected;
  return x2;
}

// Directions about `axis` from `sample`, binned by P(angle < α) = cdf(cos α) into `polar` bins
// and, for the z axis, by azimuth into `azimuthal` bins; all bins have the same probability.
template <class Sample, class Cdf>
double binnedChiSquare(const Vec3& axis, Sample sample, Cdf cdf, int polar, int azimuthal,
                       int total) {
  std::vector<int> counts(size_t(polar) * azimuthal);
  for (int i = 0; i < total; ++i) {
    Sampler s(uint64_t(polar * 131 + azimuthal), uint32_t(i));
    const Vec3 w = sample(s.get2D());
    const double c = std::clamp(double(dot(w, axis)), -1.0, 1.0);
    const int a = std::min(polar - 1, int(cdf(c) * polar));
    const double phi = std::atan2(double(w.y), double(w.x)) + kPi;
    const int b = azimuthal == 1 ? 0 : std::min(azimuthal - 1, int(phi / (2 * kPi) * azimuthal));
    ++counts[size_t(a) * azimuthal + b];
  }
  return chiSquare(counts, total);
}

// 63 degrees of freedom: χ² > 110 has probability below 1e-4 for a correct sampler. (The
// Sobol points are stratified, so a correct sampler lands far below.)
constexpr double kCritical63 = 110, kCritical15 = 43;

TEST(DirectionSampling, CosSinTurnMatchesLibm) {
  double worst = 0;
  for (uint32_t i = 0; i < (1u << 20); ++i) {
    const float u = float(i) * 0x1.0p-20f;
    const Vec2 cs = cosSinTurn(u);
    const double phi = 2 * std::numbers::pi * double(u);
    worst = std::max({worst, std::abs(cs.x - std::cos(phi)), std::abs(cs.y - std::sin(phi))});
  }
  EXPECT_LT(worst, 2e-7);
  const Vec2 last = cosSinTurn(0.99999994f);  // the largest u below 1
  EXPECT_NEAR(last.x, 1, 1e-7);
  EXPECT_LE(std::abs(last.y), 1e-6f);
}

TEST(DirectionSampling, CosineHemisphereMatchesCosOverPi) {
  const Vec3 z{0, 0, 1};
  // P(θ < t) = sin² t = 1 − cos² t.
  auto cdf = [](double c) { return 1 - c * c; };
  EXPECT_LT(binnedChiSquare(
                z, [&](Vec2 u) { return cosineHemisphere(z, u); }, cdf, 8, 8, 64000),
            kCritical63);
  for (const Vec3& axis : {normalize(Vec3{1, 2, -0.5f}), Vec3{0, 0, -1}, Vec3{0, -1, 0}})
    EXPECT_LT(binnedChiSquare(
                  axis, [&](Vec2 u) { return cosineHemisphere(axis, u); }, cdf, 16, 1, 32000),
              kCritical15);
  // A wrong density is caught: uniform directions over the hemisphere are not cosine-weighted.
  auto uniform = [&](Vec2 u) { return aboutAxis(z, u.x, 2 * float(kPi) * u.y); };
  EXPECT_GT(binnedChiSquare(z, uniform, cdf, 8, 8, 64000), 10 * kCritical63);
}

TEST(DirectionSampling, PhongLobeMatchesItsDensity) {
  for (float n : {1.0f, 20.0f, 300.0f}) {
    // P(α < t) = 1 − cos^(n+1) t.
    auto cdf = [n](double c) { return 1 - std::pow(std::max(c, 0.0), n + 1); };
    const Vec3 z{0, 0, 1};
    EXPECT_LT(binnedChiSquare(
                  z, [&](Vec2 u) { return cosinePowerLobe(z, n, u); }, cdf, 8, 8, 64000),
              kCritical63)
        << "n = " << n;
    const Vec3 axis = normalize(Vec3{-0.3f, 0.9f, 0.2f});
    EXPECT_LT(binnedChiSquare(
                  axis, [&](Vec2 u) { return cosinePowerLobe(axis, n, u); }, cdf, 16, 1, 32000),
              kCritical15)
        << "n = " << n;
  }
}

}  // namespace
}  // namespace kousen
