#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "kousen/sampling/sampler.h"

namespace kousen {
namespace {

// Samples `n` of pair `pair` of one pixel.
std::vector<Vec2> pairOf(uint64_t seed, int pair, uint32_t n, uint32_t first = 0) {
  std::vector<Vec2> out;
  for (uint32_t i = first; i < first + n; ++i) {
    Sampler s(seed, i);
    Vec2 v{};
    for (int k = 0; k <= pair; ++k) v = s.get2D();
    out.push_back(v);
  }
  return out;
}

// A (0, m, 2)-net in base 2: every elementary box 2^-a × 2^-b with a + b = m holds one point.
void expectNet(const std::vector<Vec2>& points, int m) {
  ASSERT_EQ(points.size(), size_t(1) << m);
  for (int a = 0; a <= m; ++a) {
    std::set<std::pair<uint32_t, uint32_t>> cells;
    for (const Vec2& p : points) {
      ASSERT_GE(p.x, 0);
      ASSERT_LT(p.x, 1);
      ASSERT_GE(p.y, 0);
      ASSERT_LT(p.y, 1);
      cells.insert({uint32_t(p.x * float(1u << a)), uint32_t(p.y * float(1u << (m - a)))});
    }
    EXPECT_EQ(cells.size(), points.size()) << "boxes 2^-" << a << " x 2^-" << (m - a);
  }
}

TEST(Sobol, FirstTwoDimensionsAreA02Sequence) {
  std::vector<Vec2> points;
  for (uint32_t i = 0; i < 256; ++i)
    points.push_back({float(sobol0(i)) * 0x1.0p-32f, float(sobol1(i) >> 8) * 0x1.0p-24f});
  expectNet(points, 8);
  EXPECT_EQ(sobol0(1), 1u << 31);  // 1/2
  EXPECT_EQ(sobol1(2), 3u << 30);  // 3/4: the second row of Pascal's triangle
}

// The first dimension is the index bit-reversed (the radical inverse in base 2), whichever
// instructions reverse it (GFNI's affine transform where the machine has it).
TEST(Sobol, FirstDimensionIsTheIndexReversed) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100000; ++i) {
    const uint32_t x = i < 64 ? uint32_t(i) : uint32_t(rng());
    uint32_t reversed = 0;
    for (int b = 0; b < 32; ++b) reversed |= (x >> b & 1u) << (31 - b);
    ASSERT_EQ(sobol0(x), reversed) << x;
  }
}

// Peeking draws nothing: peek2D(n) is what get2D returns after n more pairs, and the draws
// that follow are those of a sampler never peeked at.
TEST(Sampler, PeekingAheadDrawsNothing) {
  Sampler a(99, 7), b(99, 7);
  (void)a.get1D(), (void)b.get1D();  // a spare is left over in both
  EXPECT_TRUE(a.hasSpare());
  const Vec2 next = a.peek2D(), later = a.peek2D(2);
  EXPECT_EQ(a.get1D(), b.get1D());  // the spare, unaffected
  EXPECT_FALSE(a.hasSpare());
  EXPECT_EQ(a.get2D(), next);
  (void)a.get2D();
  EXPECT_EQ(a.get2D(), later);
  (void)b.get2D(), (void)b.get2D();
  EXPECT_EQ(b.get2D(), later);
}

TEST(Sampler, EveryPairIsAnOwenScrambledNetOverPowerOfTwoPrefixes) {
  for (uint64_t seed : {1ull, 99ull, 123456789ull})
    for (int pair = 0; pair < 6; ++pair) {
      expectNet(pairOf(seed, pair, 256), 8);
      expectNet(pairOf(seed, pair, 16), 4);  // the first 16 samples of a pixel on their own
    }
}

TEST(Sampler, TwoOneDimensionalDrawsShareANet) {
  // get1D, get2D, get1D: the two 1D values are one pair, stratified jointly; the 2D value
  // between them is a pair of its own.
  for (uint64_t seed : {3ull, 77ull}) {
    std::vector<Vec2> shared, between;
    for (uint32_t i = 0; i < 256; ++i) {
      Sampler s(seed, i);
      const float a = s.get1D();
      between.push_back(s.get2D());
      shared.push_back({a, s.get1D()});
    }
    expectNet(shared, 8);
    expectNet(between, 8);
    EXPECT_EQ(between, pairOf(seed, 1, 256));
  }
}

TEST(Sampler, OwenScrambleKeepsPrefixesAndPermutes) {
  // Bit k of the result depends only on bits above k: values agreeing in their top j bits
  // still agree in their top j bits after scrambling.
  for (uint32_t seed : {0u, 7u, 0xdeadbeefu}) {
    std::set<uint32_t> top;
    for (uint32_t v = 0; v < 4096; ++v) top.insert(owenScramble(v << 20, seed) >> 20);
    EXPECT_EQ(top.size(), 4096u);  // a permutation of the 12-bit prefixes
    const uint32_t a = owenScramble(0xabc00000u | 0x12345u, seed),
                   b = owenScramble(0xabc00000u | 0x54321u, seed);
    EXPECT_EQ(a >> 20, b >> 20);
  }
}

TEST(Sampler, DeterministicUniformAndPairsIndependent) {
  Sampler a(42, 7), b(42, 7);
  for (int k = 0; k < 10; ++k) {
    const Vec2 u = a.get2D(), v = b.get2D();
    EXPECT_EQ(u.x, v.x);
    EXPECT_EQ(u.y, v.y);
  }
  // Over many pixels and samples: means of 1/2, and no correlation between pairs (without the
  // per-pair shuffle, pair 0 and pair 1 would be the same points).
  double sum = 0, sumXY = 0, n = 0;
  for (uint64_t pixel = 0; pixel < 64; ++pixel)
    for (uint32_t i = 0; i < 64; ++i) {
      Sampler s(pixel, i);
      const Vec2 p = s.get2D(), q = s.get2D();
      sum += p.x + q.x;
      sumXY += (p.x - 0.5) * (q.x - 0.5);
      ++n;
    }
  EXPECT_NEAR(sum / (2 * n), 0.5, 0.01);
  EXPECT_NEAR(sumXY / n / (1.0 / 12), 0, 0.05);  // the correlation coefficient
  EXPECT_NE(Sampler(1, 0).get2D().x, Sampler(2, 0).get2D().x);
}

}  // namespace
}  // namespace kousen
