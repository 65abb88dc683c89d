#include "kousen/render/sampler.h"

#include <bit>

#include "kousen/math/hash.h"

namespace kousen {

namespace {

uint32_t reverseBits(uint32_t x) {
  x = (x << 16) | (x >> 16);
  x = ((x & 0x00ff00ffu) << 8) | ((x & 0xff00ff00u) >> 8);
  x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
  x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
  return ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
}

}  // namespace

uint32_t sobol0(uint32_t index) { return reverseBits(index); }

uint32_t sobol1(uint32_t index) {
  // Direction numbers of the second dimension (primitive polynomial x + 1): v0 = 1/2 and
  // v_k = v_{k−1} ⊕ v_{k−1}/2, i.e. the rows of Pascal's triangle mod 2.
  uint32_t result = 0, v = 1u << 31;
  for (; index; index >>= 1, v ^= v >> 1)
    if (index & 1) result ^= v;
  return result;
}

uint32_t owenScramble(uint32_t bits, uint32_t seed) {
  // On the reversed bits, a bit's flip may depend only on the bits below it: adding the seed
  // and xor-ing in products with even constants carry information only upwards (Laine and
  // Karras' construction).
  uint32_t x = reverseBits(bits);
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return reverseBits(x);
}

Vec2 Sampler::get2D() {
  const uint64_t h = hashCombine(seed_, pair_++);
  // Shuffle the order of the pixel's samples for this pair (an Owen scramble of the index is a
  // permutation that keeps every power-of-two prefix a power-of-two block), then scramble the
  // two coordinates.
  const uint32_t i = owenScramble(index_, uint32_t(h));
  const uint32_t x = owenScramble(sobol0(i), uint32_t(h >> 32));
  const uint32_t y = owenScramble(sobol1(i), uint32_t(mix64(h)));
  // 24 bits: the largest value is below 1 after rounding to float.
  return {float(x >> 8) * 0x1.0p-24f, float(y >> 8) * 0x1.0p-24f};
}

}  // namespace kousen
