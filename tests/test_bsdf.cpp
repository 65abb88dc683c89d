// The path tracer's BSDFs: each one's sampling against its own density by a χ² test over the
// whole sphere (as pbrt and Mitsuba test theirs), the sample weight against f·|cos|/pdf, the
// albedo (≤ 1 at every angle, = 1 where nothing is lost), reciprocity, the GGX and Beckmann
// distributions' normalizations, and Beckmann's tighter highlight.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "kousen/material/bsdf.h"

namespace kousen {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 fromAngles(double theta, double phi) {
  return {float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
          float(std::cos(theta))};
}
Vec3 outgoing(float cosTheta) {
  return {std::sqrt(1 - cosTheta * cosTheta) * 0.8f, std::sqrt(1 - cosTheta * cosTheta) * 0.6f,
          cosTheta};
}

Material diffuse(float albedo) {
  Material m;
  m.diffuse = Rgb{albedo};
  return m;
}
Material conductor(float roughness) {
  Material m = diffuse(0);
  m.conductor = true, m.eta = {0.2f, 0.92f, 1.1f}, m.k = {3.9f, 2.45f, 2.14f};  // gold
  m.roughness = roughness;
  return m;
}
Material whiteMirror(float roughness) {
  Material m = diffuse(0);
  m.reflect = Rgb{1.0f}, m.roughness = roughness;
  return m;
}
Material glass(float roughness, float ior = 1.5f) {
  Material m = diffuse(0);
  m.transmit = Rgb{1.0f}, m.ior = ior, m.roughness = roughness;
  return m;
}
Material plastic(float coatRoughness, float albedo = 0.8f) {
  Material m = diffuse(albedo);
  m.coat = {1.5f, coatRoughness};
  return m;
}
Material beckmann(Material m) {
  m.distribution = Distribution::kBeckmann;
  return m;
}
Material mixture() {
  Material m = diffuse(0.3f);
  m.reflect = Rgb{0.2f}, m.transmit = Rgb{0.4f}, m.ior = 1.5f, m.roughness = 0.3f;
  m.coat = {1.4f, 0.2f};
  return m;
}

struct Case {
  const char* name;
  Material m;
  bool entering = true;
};

std::vector<Case> roughCases() {
  return {{"lambertian", diffuse(0.7f)},
          {"gold a=0.05", conductor(0.05f)},
          {"gold a=0.3", conductor(0.3f)},
          {"gold a=0.9", conductor(0.9f)},
          {"glass a=0.1", glass(0.1f)},
          {"glass a=0.4", glass(0.4f)},
          {"glass a=0.4 from inside", glass(0.4f), false},
          {"dense glass a=0.7 from inside", glass(0.7f, 2.4f), false},
          {"plastic a=0.1", plastic(0.1f)},
          {"plastic a=0.5", plastic(0.5f)},
          {"mixture", mixture()},
          {"mixture from inside", mixture(), false},
          {"Beckmann gold a=0.05", beckmann(conductor(0.05f))},
          {"Beckmann gold a=0.3", beckmann(conductor(0.3f))},
          {"Beckmann gold a=0.9", beckmann(conductor(0.9f))},
          {"Beckmann glass a=0.2", beckmann(glass(0.2f))},
          {"Beckmann glass a=0.5 from inside", beckmann(glass(0.5f)), false},
          {"Beckmann plastic a=0.3", beckmann(plastic(0.3f))}};
}

// χ² of sampled directions against the density `pdf`: bins uniform in θ ∈ [0, π] and
// φ ∈ [0, 2π), expected counts from the density integrated over each bin, bins expected to hold
// fewer than 5 pooled; failed samples are one more bin (the density's missing mass). Returns the
// probability of a χ² at least this large for a correct sampler (Wilson–Hilferty).
double chiSquarePValue(const std::function<std::optional<Vec3>(std::mt19937&)>& sample,
                       const std::function<float(const Vec3&)>& pdf, int samples) {
  constexpr int kTheta = 16, kPhi = 32, kSub = 24;
  std::vector<double> observed(kTheta * kPhi + 1, 0), expected(kTheta * kPhi + 1, 0);
  std::mt19937 rng(12345);
  for (int i = 0; i < samples; ++i) {
    const auto w = sample(rng);
    if (!w) {
      ++observed.back();
      continue;
    }
    const double theta = std::acos(std::clamp(double(w->z), -1.0, 1.0));
    double phi = std::atan2(double(w->y), double(w->x));
    if (phi < 0) phi += 2 * kPi;
    const int a = std::min(kTheta - 1, int(theta / kPi * kTheta));
    const int b = std::min(kPhi - 1, int(phi / (2 * kPi) * kPhi));
    ++observed[size_t(a) * kPhi + b];
  }
  const double dt = kPi / kTheta / kSub, dp = 2 * kPi / kPhi / kSub;
  double mass = 0;
  for (int a = 0; a < kTheta * kSub; ++a)
    for (int b = 0; b < kPhi * kSub; ++b) {
      const double theta = (a + 0.5) * dt, phi = (b + 0.5) * dp;
      const double p = pdf(fromAngles(theta, phi)) * std::sin(theta) * dt * dp;
      expected[size_t(a / kSub) * kPhi + b / kSub] += p * samples;
      mass += p;
    }
  expected.back() = std::max(0.0, 1 - mass) * samples;
  double x2 = 0, pooledObserved = 0, pooledExpected = 0;
  int bins = 0;
  for (size_t i = 0; i < expected.size(); ++i) {
    if (expected[i] < 5) {
      pooledObserved += observed[i], pooledExpected += expected[i];
      continue;
    }
    x2 += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    ++bins;
  }
  if (pooledExpected >= 5) {
    x2 += (pooledObserved - pooledExpected) * (pooledObserved - pooledExpected) / pooledExpected;
    ++bins;
  } else if (pooledObserved > 20) {
    return 0;  // many samples where the density says there are almost none
  }
  const double k = bins - 1;
  const double z = (std::cbrt(x2 / k) - (1 - 2 / (9 * k))) / std::sqrt(2 / (9 * k));
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

std::optional<Vec3> sampleDirection(const Bsdf& bsdf, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0, 1);
  const float a = u(rng), b = u(rng), c = u(rng), d = u(rng);
  const auto s = bsdf.sample(a, {b, c}, d);
  if (!s) return std::nullopt;
  return s->wi;
}

TEST(Bsdf, SamplingMatchesItsDensity) {
  for (const Case& c : roughCases())
    for (float cosO : {0.95f, 0.6f, 0.15f}) {
      const Bsdf bsdf(c.m, {}, outgoing(cosO), c.entering);
      ASSERT_TRUE(bsdf.hasNonDelta());
      const double p =
          chiSquarePValue([&](std::mt19937& rng) { return sampleDirection(bsdf, rng); },
                          [&](const Vec3& wi) { return bsdf.pdf(wi); }, 400000);
      // Forty-odd tests: at 1e-4 each a correct sampler fails one of them with probability 0.4%.
      EXPECT_GT(p, 1e-4) << c.name << ", cos θo = " << cosO;
    }
}

TEST(Bsdf, ChiSquareCatchesAWrongDensity) {
  // The sampler of α = 0.3 against the density of α = 0.36, and a density without the masking
  // term G1 in its visible normals: both refused.
  const Vec3 wo = outgoing(0.5f);
  const Material a = whiteMirror(0.3f), b = whiteMirror(0.36f);
  const Bsdf rough(a, {}, wo, true), rougher(b, {}, wo, true);
  auto sample = [&](std::mt19937& rng) { return sampleDirection(rough, rng); };
  EXPECT_LT(chiSquarePValue(
                sample, [&](const Vec3& wi) { return rougher.pdf(wi); }, 400000),
            1e-6);
  const Microfacet ggx(Distribution::kGgx, 0.3f);
  auto withoutMasking = [&](const Vec3& wi) {
    const Vec3 h = normalize(wo + wi);
    return wi.z > 0 ? std::max(0.0f, dot(wo, h)) * ggx.d(h) / wo.z / (4 * dot(wo, h)) : 0.0f;
  };
  EXPECT_LT(chiSquarePValue(sample, withoutMasking, 400000), 1e-6);
}

TEST(Bsdf, SampleWeightIsFCosOverPdf) {
  std::vector<Case> cases = roughCases();
  for (const Case& c : cases)
    for (float cosO : {0.9f, 0.4f, 0.05f}) {
      const Bsdf bsdf(c.m, {}, outgoing(cosO), c.entering);
      std::mt19937 rng(7);
      std::uniform_real_distribution<float> u(0, 1);
      for (int i = 0; i < 2000; ++i) {
        const float a = u(rng), b = u(rng), cc = u(rng), d = u(rng);
        const auto s = bsdf.sample(a, {b, cc}, d);
        if (!s || s->delta) continue;
        const Rgb expected = bsdf.f(s->wi) * (std::abs(s->wi.z) / bsdf.pdf(s->wi));
        for (int k = 0; k < 3; ++k)
          ASSERT_NEAR(s->weight[k], expected[k], 1e-4f * std::max(1.0f, expected[k]))
              << c.name << " sample " << i;
        ASSERT_TRUE(isFinite(s->weight));
      }
    }
}

// The directional albedo ∫ f |cos θi| dωi (plus the delta lobes) as the mean sample weight, with
// its standard error.
std::pair<double, double> albedo(const Material& m, float cosO, bool entering) {
  const Bsdf bsdf(m, {}, outgoing(cosO), entering);
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> u(0, 1);
  double sum = 0, sum2 = 0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const float a = u(rng), b = u(rng), c = u(rng), d = u(rng);
    const auto s = bsdf.sample(a, {b, c}, d);
    const double w = s ? maxComponent(s->weight) : 0;
    sum += w, sum2 += w * w;
  }
  const double mean = sum / kN;
  return {mean, std::sqrt(std::max(0.0, sum2 / kN - mean * mean) / kN)};
}

TEST(Bsdf, AlbedoIsAtMostOneAtEveryAngle) {
  std::vector<Case> cases = {{"white rough mirror a=0.2", whiteMirror(0.2f)},
                             {"white rough mirror a=1", whiteMirror(1.0f)},
                             {"rough glass a=0.3", glass(0.3f)},
                             {"rough glass a=0.3 from inside", glass(0.3f), false},
                             {"rough glass a=1", glass(1.0f)},
                             {"white plastic a=0.3", plastic(0.3f, 1)},
                             {"white smooth plastic", plastic(0, 1)},
                             {"mixture", mixture()},
                             {"white Beckmann mirror a=0.2", beckmann(whiteMirror(0.2f))},
                             {"white Beckmann mirror a=1", beckmann(whiteMirror(1.0f))},
                             {"Beckmann glass a=0.3 from inside", beckmann(glass(0.3f)), false}};
  for (const Case& c : cases)
    for (float cosO : {1.0f, 0.7f, 0.3f, 0.1f, 0.02f}) {
      const auto [mean, error] = albedo(c.m, cosO, c.entering);
      EXPECT_LE(mean, 1 + 4 * error) << c.name << ", cos θo = " << cosO;
      EXPECT_GT(mean, 0.2) << c.name << ", cos θo = " << cosO;  // and not lost to bugs
    }
}

TEST(Bsdf, LosslessLobesHaveAlbedoOne) {
  // Lambertian, a smooth white mirror and smooth glass (reflection + refraction) keep every bit
  // of the flux; a narrow white GGX mirror nearly all of it at normal incidence.
  for (float cosO : {1.0f, 0.5f, 0.05f}) {
    EXPECT_NEAR(albedo(diffuse(1), cosO, true).first, 1, 1e-6);
    EXPECT_NEAR(albedo(whiteMirror(0), cosO, true).first, 1, 1e-6);
    EXPECT_NEAR(albedo(glass(0), cosO, true).first, 1, 1e-6);
    EXPECT_NEAR(albedo(glass(0), cosO, false).first, 1, 1e-6);
  }
  const auto [mean, error] = albedo(whiteMirror(0.01f), 1, true);
  EXPECT_NEAR(mean, 1, 1e-3 + 4 * error);
}

TEST(Bsdf, ReflectionIsReciprocal) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.05f, 1);
  for (const Material& m : {conductor(0.3f), plastic(0.2f), glass(0.4f), mixture(),
                            beckmann(conductor(0.3f)), beckmann(mixture())})
    for (int i = 0; i < 200; ++i) {
      const Vec3 a = normalize(Vec3{u(rng) - 0.5f, u(rng) - 0.5f, u(rng)});
      const Vec3 b = normalize(Vec3{u(rng) - 0.5f, u(rng) - 0.5f, u(rng)});
      const Rgb fab = Bsdf(m, {}, a, true).f(b), fba = Bsdf(m, {}, b, true).f(a);
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(fab[k], fba[k], 1e-4f * std::max(1.0f, fab[k]));
    }
}

TEST(Bsdf, RoughTransmissionObeysSnellOnAverage) {
  // A narrow rough glass lobe refracts about Snell's direction, sin θt = sin θi / η, on the far
  // side of the normal (the median: GGX's long tails scatter a few samples widely).
  const Vec3 wo = outgoing(0.6f);
  const Material m = glass(0.01f);
  const Bsdf bsdf(m, {}, wo, true);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<float> sines;
  for (int i = 0; i < 1001; ++i) {
    const float a = u(rng), b = u(rng), c = u(rng);
    const auto s = bsdf.sample(a, {b, c}, 0.9999f);  // always past the Fresnel choice
    if (!s || s->wi.z >= 0) continue;
    sines.push_back(std::sqrt(1 - s->wi.z * s->wi.z) * (s->wi.x * wo.x < 0 ? 1 : -1));
  }
  ASSERT_GT(sines.size(), 900u);
  std::nth_element(sines.begin(), sines.begin() + sines.size() / 2, sines.end());
  EXPECT_NEAR(sines[sines.size() / 2], 0.8f / 1.5f, 2e-3f);
}

TEST(Microfacet, DistributionsAreNormalized) {
  // ∫ D(h) cos θh dω = 1 (projected microfacet area is the macro-surface), and the visible
  // normals from any direction have total probability 1: the masking term G1 is D's own.
  for (const Distribution kind : {Distribution::kGgx, Distribution::kBeckmann})
    for (float alpha : {0.05f, 0.3f, 1.0f}) {
      const Microfacet ggx(kind, alpha);
      constexpr int kT = 2000, kP = 64;
      double projected = 0, visible[3] = {0, 0, 0};
      const Vec3 views[3] = {outgoing(1), outgoing(0.5f), outgoing(0.05f)};
      for (int a = 0; a < kT; ++a)
        for (int b = 0; b < kP; ++b) {
          const double theta = (a + 0.5) * (kPi / 2) / kT, phi = (b + 0.5) * 2 * kPi / kP;
          const double dw = std::sin(theta) * (kPi / 2 / kT) * (2 * kPi / kP);
          const Vec3 h = fromAngles(theta, phi);
          projected += ggx.d(h) * h.z * dw;
          for (int v = 0; v < 3; ++v) visible[v] += ggx.visibleD(views[v], h) * dw;
        }
      EXPECT_NEAR(projected, 1, 2e-3) << "alpha " << alpha;
      for (double v : visible) EXPECT_NEAR(v, 1, 2e-3) << "alpha " << alpha;
    }
}

// At the same α, a Beckmann mirror puts more of its reflection near the mirror direction than
// GGX, whose tails spread it: from straight above, the albedo within 3α of the mirror direction
// (half-vectors within 1.5α: 1 − e^(−2.25) ≈ 0.89 of Beckmann's normals, 2.25/3.25 ≈ 0.69 of
// GGX's, for small α), while both peak alike at the normal (D = 1/(πα²)).
TEST(Microfacet, BeckmannHighlightIsTighterThanGgx) {
  for (const float alpha : {0.02f, 0.1f}) {
    const Microfacet ggx(Distribution::kGgx, alpha), beck(Distribution::kBeckmann, alpha);
    EXPECT_NEAR(ggx.d({0, 0, 1}), beck.d({0, 0, 1}), 1e-5f * ggx.d({0, 0, 1}));
    double within[2] = {0, 0};
    const int n = 200000;
    for (int k = 0; k < 2; ++k) {
      const Material m = k ? beckmann(whiteMirror(alpha)) : whiteMirror(alpha);
      const Bsdf bsdf(m, {}, {0, 0, 1}, true);
      std::mt19937 rng(11);
      std::uniform_real_distribution<float> u(0, 1);
      for (int i = 0; i < n; ++i) {
        const float a = u(rng), b = u(rng), c = u(rng), d = u(rng);
        const auto s = bsdf.sample(a, {b, c}, d);
        if (s && std::acos(std::clamp(s->wi.z, -1.0f, 1.0f)) < 3 * alpha)
          within[k] += maxComponent(s->weight) / n;
      }
    }
    EXPECT_GT(within[1], within[0] + 0.05) << "alpha " << alpha;
    EXPECT_NEAR(within[1], 0.89, 0.03) << "alpha " << alpha;
    EXPECT_NEAR(within[0], 0.69, 0.03) << "alpha " << alpha;
  }
}

}  // namespace
}  // namespace kousen
