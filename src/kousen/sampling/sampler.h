#pragma once

#include <cstdint>

#include "kousen/math/vec.h"

namespace kousen {

// The random numbers one sample of one pixel consumes, dimension after dimension (camera
// jitter, then per bounce: light choice, light point, lobe, direction, Russian roulette, ...;
// a choice with only one outcome draws nothing).
// Each pair of dimensions is the first two dimensions of the Sobol sequence, Owen-scrambled
// (by a hash that keeps the nested stratification, after Burley 2020), and with its index
// shuffled the same way so that pairs are independent of each other. Over a pixel's first 2^k
// samples, every pair is stratified in every 2^a × 2^b grid with a + b = k, and every value is
// uniform on [0, 1). Each value is a pure function of (pixel seed, sample index, dimension):
// images are the same on any number of threads and a render can continue to more samples.
class Sampler {
 public:
  Sampler(uint64_t pixelSeed, uint32_t sampleIndex);

  // One dimension: two successive calls are the two coordinates of one pair (a pair costs
  // nearly as much to make as its first coordinate alone), so each is stratified on its own
  // and the two jointly.
  float get1D();
  Vec2 get2D();
  // What get2D() will return once `pairs` more pairs have been drawn, without drawing anything:
  // for prefetching what a later draw will read. Whether a get1D() draws a pair of its own or
  // takes the spare of the last one is hasSpare().
  Vec2 peek2D(uint32_t pairs = 0) const;
  bool hasSpare() const { return spare_ >= 0; }

 private:
  uint64_t seed_;
  uint32_t reversedIndex_;  // the sample index, bit-reversed
  uint32_t pair_ = 0;
  float spare_ = -1;  // the second coordinate of the last get1D's pair, or −1 once used

  uint32_t sobolIndex(uint32_t seed) const;
  Vec2 pair(uint32_t index) const;
  static float toUnit(uint32_t bits) { return float(bits >> 8) * 0x1.0p-24f; }
};

// Owen scrambling of a 32-bit fraction: flips of each bit that depend only on the bits above
// it, chosen by `seed`. Keeps (0, m, 2)-net stratification; exposed for tests.
uint32_t owenScramble(uint32_t bits, uint32_t seed);

// The first two dimensions of the Sobol sequence, as 32-bit fractions.
uint32_t sobol0(uint32_t index);
uint32_t sobol1(uint32_t index);

}  // namespace kousen
