// The guide table against the binary search it stands in for: the same entry for every u, on
// distributions with empty and dominant entries, at and beside every CDF value.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "kousen/math/guided_cdf.h"

namespace kousen {
namespace {

uint32_t bySearch(const std::vector<float>& cdf, float u) {
  return uint32_t(std::min<size_t>(
      size_t(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin()), cdf.size() - 1));
}

// Normalized running sums of `weights`, as the samplers build them.
std::vector<float> cdfOf(const std::vector<double>& weights) {
  double total = 0;
  for (double w : weights) total += w;
  std::vector<float> cdf;
  double run = 0;
  for (double w : weights) cdf.push_back(float((run += w) / total));
  return cdf;
}

void expectSameAsSearch(const std::vector<float>& cdf, std::mt19937& rng) {
  const GuidedCdf guided(cdf);
  ASSERT_EQ(guided.size(), cdf.size());
  std::vector<float> us = {0.0f, 0.99999994f, 1.0f};
  for (float c : cdf)
    for (float u : {c, std::nextafter(c, 0.0f), std::nextafter(c, 2.0f)}) us.push_back(u);
  std::uniform_real_distribution<float> uniform(0, 1);
  for (int i = 0; i < 20000; ++i) us.push_back(uniform(rng));
  for (size_t k = 0; k < cdf.size() + 1; ++k)  // the guide's own steps and their neighbours
    for (float u :
         {float(k) / float(cdf.size()), std::nextafter(float(k) / float(cdf.size()), 0.0f)})
      us.push_back(u);
  for (float u : us) {
    if (!(u >= 0 && u <= 1)) continue;
    ASSERT_EQ(guided.find(u), bySearch(cdf, u)) << "u = " << u << ", " << cdf.size() << " entries";
  }
}

TEST(GuidedCdf, FindsWhatTheBinarySearchFinds) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> w(0, 1);
  for (size_t n : {size_t(1), size_t(2), size_t(3), size_t(17), size_t(256), size_t(1000)}) {
    std::vector<double> uniform(n, 1.0), random(n), peaked(n, 1e-6), sparse(n, 0.0);
    for (double& x : random) x = w(rng);
    peaked[n / 3] = 1e6;  // a sun: nearly all of the probability in one entry
    for (size_t i = 0; i < n; i += 7) sparse[i] = w(rng) + 0.1;  // empty entries between
    for (const auto* weights : {&uniform, &random, &peaked, &sparse}) {
      std::vector<float> cdf = cdfOf(*weights);
      expectSameAsSearch(cdf, rng);
      cdf.back() = 1;
      expectSameAsSearch(cdf, rng);
    }
  }
}

TEST(GuidedCdf, LowerIsWhereAnEntryBegins) {
  const GuidedCdf g(std::vector<float>{0.25f, 0.25f, 1.0f});
  EXPECT_EQ(g.lower(0), 0.0f);
  EXPECT_EQ(g.lower(2), 0.25f);
  EXPECT_EQ(g.find(0.1f), 0u);
  EXPECT_EQ(g.find(0.25f), 2u);  // the empty entry 1 is never chosen
  EXPECT_EQ(g.find(1.0f), 2u);
}

}  // namespace
}  // namespace kousen
