#include <gtest/gtest.h>

#include <set>

#include "kousen/render/pixel_sampler.h"

namespace kousen {
namespace {

TEST(PixelSampler, OneSampleIsThePixelCentre) {
  const Vec2 s = pixelSample(0, 1, 12345);
  EXPECT_EQ(s.x, 0.5f);
  EXPECT_EQ(s.y, 0.5f);
}

TEST(PixelSampler, PermuteIsABijection) {
  for (uint32_t n : {1u, 2u, 3u, 7u, 16u, 100u, 1000u}) {
    std::set<uint32_t> seen;
    for (uint32_t i = 0; i < n; ++i) seen.insert(permute(i, n, 0xabcdef12345ull + n));
    EXPECT_EQ(seen.size(), n);
    EXPECT_LT(*seen.rbegin(), n);
  }
}

TEST(PixelSampler, SamplesAreStratified) {
  for (uint32_t count : {4u, 9u, 16u, 5u, 12u}) {
    const uint32_t m = uint32_t(std::ceil(std::sqrt(double(count))));
    const uint32_t n = (count + m - 1) / m;
    std::set<std::pair<int, int>> cells;
    for (uint32_t i = 0; i < count; ++i) {
      const Vec2 s = pixelSample(i, count, 99);
      ASSERT_GE(s.x, 0);
      ASSERT_LT(s.x, 1);
      ASSERT_GE(s.y, 0);
      ASSERT_LT(s.y, 1);
      cells.insert({int(s.x * m), int(s.y * n)});
    }
    EXPECT_EQ(cells.size(), count) << "two samples share a stratum for count " << count;
  }
}

TEST(PixelSampler, SamplesAreUniformOverThePixel) {
  // Over many pixels, every sample index is uniform: the mean position is the centre.
  double sx = 0, sy = 0;
  const int pixels = 20000;
  for (int p = 0; p < pixels; ++p) {
    const Vec2 s = pixelSample(2, 5, uint64_t(p) * 7919);
    sx += s.x, sy += s.y;
  }
  EXPECT_NEAR(sx / pixels, 0.5, 0.01);
  EXPECT_NEAR(sy / pixels, 0.5, 0.01);
}

}  // namespace
}  // namespace kousen
