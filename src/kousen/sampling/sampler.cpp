#include "kousen/sampling/sampler.h"

#include <array>
#include <type_traits>
#include <utility>

#include "kousen/math/hash.h"

#ifdef __GFNI__
#include <immintrin.h>
#endif

namespace kousen {

namespace {

constexpr uint32_t reverseBits(uint32_t x) {
#ifdef __GFNI__
  // Three reversals a pair: with GFNI, the bits of each byte are reversed by one affine
  // transform over GF(2) (the anti-diagonal matrix), where the shifts and masks take twelve
  // instructions.
  if (!std::is_constant_evaluated()) {
    const __m128i bytes = _mm_gf2p8affine_epi64_epi8(
        _mm_cvtsi32_si128(int(x)), _mm_set1_epi64x(int64_t(0x8040201008040201ull)), 0);
    return __builtin_bswap32(uint32_t(_mm_cvtsi128_si32(bytes)));
  }
#endif
  x = __builtin_bswap32(x);
  x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
  x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
  return ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
}

// Owen scrambling in the bit-reversed domain, where a bit's flip may depend only on the bits
// below it: adding the seed and xor-ing in products with even constants carry information
// only upwards (Laine and Karras' construction).
uint32_t scrambleReversed(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

// The second Sobol dimension is linear over GF(2) in the index bits, with direction numbers
// (primitive polynomial x + 1) v0 = 1/2, v_k = v_{k−1} ⊕ v_{k−1}/2 (Pascal's triangle mod 2):
// tabulated per index byte, four lookups instead of a loop over 32 bits. The table holds the
// values bit-reversed, the form the Owen scramble works on.
constexpr auto kSobol1Reversed = [] {
  std::array<std::array<uint32_t, 256>, 4> table{};
  uint32_t v[32];
  v[0] = 1u << 31;
  for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
  for (int b = 0; b < 4; ++b)
    for (uint32_t x = 0; x < 256; ++x) {
      uint32_t sum = 0;
      for (int j = 0; j < 8; ++j)
        if (x >> j & 1) sum ^= v[8 * b + j];
      table[b][x] = reverseBits(sum);
    }
  return table;
}();

uint32_t sobol1Reversed(uint32_t index) {
  return kSobol1Reversed[0][index & 0xff] ^ kSobol1Reversed[1][index >> 8 & 0xff] ^
         kSobol1Reversed[2][index >> 16 & 0xff] ^ kSobol1Reversed[3][index >> 24];
}

}  // namespace

uint32_t sobol0(uint32_t index) { return reverseBits(index); }

uint32_t sobol1(uint32_t index) { return reverseBits(sobol1Reversed(index)); }

uint32_t owenScramble(uint32_t bits, uint32_t seed) {
  return reverseBits(scrambleReversed(reverseBits(bits), seed));
}

Sampler::Sampler(uint64_t pixelSeed, uint32_t sampleIndex)
    : seed_(pixelSeed), reversedIndex_(reverseBits(sampleIndex)) {}

// Shuffles the order of the pixel's samples for one pair: an Owen scramble of the index is a
// permutation that keeps every power-of-two prefix a power-of-two block.
uint32_t Sampler::sobolIndex(uint32_t seed) const {
  return reverseBits(scrambleReversed(reversedIndex_, seed));
}

// Each coordinate is scrambled on its own, in the bit-reversed form (sobol0 is the reversed
// index itself); 24 bits keep the largest value below 1 after rounding to float. The pair's
// three seeds come from one hash of the pixel's (already mixed) seed stepped by the pair: the
// splitmix64 stream of the pixel. The third is the high half of an odd multiple of that hash,
// whose carries make it depend on all of its bits.
Vec2 Sampler::get2D() { return pair(pair_++); }

Vec2 Sampler::peek2D(uint32_t pairs) const { return pair(pair_ + pairs); }

Vec2 Sampler::pair(uint32_t index) const {
  const uint64_t h = mix64(seed_ + uint64_t(index) * 0x9e3779b97f4a7c15ull);
  const uint32_t i = sobolIndex(uint32_t(h));
  const uint32_t seedY = uint32_t((h * 0xd6e8feb86659fd93ull) >> 32);
  return {toUnit(reverseBits(scrambleReversed(i, uint32_t(h >> 32)))),
          toUnit(reverseBits(scrambleReversed(sobol1Reversed(i), seedY)))};
}

float Sampler::get1D() {
  if (spare_ >= 0) return std::exchange(spare_, -1.0f);
  const Vec2 v = get2D();
  spare_ = v.y;
  return v.x;
}

}  // namespace kousen
