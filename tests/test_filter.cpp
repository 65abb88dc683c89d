// Reconstruction filters by importance sampling: the offsets follow |f|, the weights restore f.

#include <gtest/gtest.h>

#include "kousen/sampling/filter.h"
#include "kousen/sampling/sampler.h"
#include "test_util.h"

namespace kousen {
namespace {

using Kind = PixelFilter::Kind;

// ∫ f₁(x)·g(x) dx / ∫ f₁ by the midpoint rule: what the weighted samples must average to.
template <class G>
double filterMean(const PixelFilter& f, G g) {
  double num = 0, den = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = -f.radius() + (i + 0.5) * 2 * f.radius() / n;
    num += f.evaluate1D(float(x)) * g(x);
    den += f.evaluate1D(float(x));
  }
  return num / den;
}

TEST(PixelFilter, SamplesReproduceTheFiltersMoments) {
  for (const auto& [kind, radius] :
       {std::pair{Kind::kBox, 0.5f}, std::pair{Kind::kBox, 1.0f}, std::pair{Kind::kTent, 1.0f},
        std::pair{Kind::kGaussian, 1.5f}, std::pair{Kind::kMitchell, 2.0f}}) {
    const PixelFilter f(kind, radius);
    double w = 0, wx = 0, wx2 = 0, wy2 = 0;
    const uint32_t n = 1 << 16;
    for (uint32_t i = 0; i < n; ++i) {
      const PixelFilter::Sample s = f.sample(Sampler(3, i).get2D());
      ASSERT_LE(std::abs(s.offset.x), radius);
      ASSERT_LE(std::abs(s.offset.y), radius);
      w += s.weight;
      wx += s.weight * s.offset.x;
      wx2 += s.weight * s.offset.x * s.offset.x;
      wy2 += s.weight * s.offset.y * s.offset.y;
    }
    const double variance = filterMean(f, [](double x) { return x * x; });
    SCOPED_TRACE(std::string(nameOf(kind)));
    EXPECT_NEAR(w / n, 1, 2e-3);  // the weights average to 1: a flat image stays flat
    EXPECT_NEAR(wx / n, 0, 2e-3);
    EXPECT_NEAR(wx2 / n, variance, 0.01 * variance);
    EXPECT_NEAR(wy2 / n, variance, 0.01 * variance);
  }
  EXPECT_NEAR(filterMean(PixelFilter(Kind::kTent, 1), [](double x) { return x * x; }), 1.0 / 6,
              1e-6);  // the tent's variance r²/6: the quadrature itself is right
}

TEST(PixelFilter, NonNegativeFiltersKeepAFlatImageExactAndMitchellHasNegativeLobes) {
  for (const char* filter : {"\"tent\"", "\"gaussian\"", "{\"type\": \"box\", \"radius\": 1}"}) {
    const Scene scene = test::sceneFromJson(std::string(R"({
      "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
      "image": {"width": 8, "height": 8, "spp": 16, "filter": )") +
                                            filter + R"(},
      "background": [0.25, 0.5, 1], "objects": []})");
    for (const Rgb& p : test::renderWhitted(scene).image.pixels)
      EXPECT_EQ(p, Rgb(0.25f, 0.5f, 1)) << filter;
  }
  const PixelFilter mitchell(Kind::kMitchell, 2);
  EXPECT_LT(mitchell.evaluate1D(1.5f), 0);
  int negative = 0;
  for (uint32_t i = 0; i < 4096; ++i) negative += mitchell.sample(Sampler(1, i).get2D()).weight < 0;
  EXPECT_GT(negative, 0);
}

}  // namespace
}  // namespace kousen
