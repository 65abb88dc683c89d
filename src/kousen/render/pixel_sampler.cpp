#include "kousen/render/pixel_sampler.h"

#include <bit>
#include <cmath>

#include "kousen/math/hash.h"

namespace kousen {

uint32_t permute(uint32_t i, uint32_t n, uint64_t seed) {
  if (n <= 1) return 0;
  const uint32_t mask = std::bit_ceil(n) - 1;
  const uint32_t s0 = uint32_t(seed), s1 = uint32_t(seed >> 32);
  // Each step is invertible on [0, mask]: xor with a constant, multiplication by an odd number,
  // xor with a right shift of itself. So the walk from i < n must come back below n.
  do {
    i ^= s0 & mask;
    i = (i * 0x9e3779b1u) & mask;
    i ^= i >> 5;
    i = (i * (s1 | 1u)) & mask;
    i ^= (i & mask) >> 9;
    i = (i + s1) & mask;
  } while (i >= n);
  return i;
}

Vec2 pixelSample(uint32_t index, uint32_t count, uint64_t pixelSeed) {
  if (count <= 1) return {0.5f, 0.5f};
  const uint32_t m = uint32_t(std::ceil(std::sqrt(double(count))));
  const uint32_t n = (count + m - 1) / m;
  // The hashed permutation spreads the chosen cells; the random rotation on top makes every
  // cell equally likely for each index (the permutation alone is not uniform over seeds).
  const uint64_t h0 = mix64(pixelSeed);
  const uint32_t cell = uint32_t((permute(index, m * n, h0) + mix64(h0) % (m * n)) % (m * n));
  const uint64_t h = hashCombine(pixelSeed, index);
  const float jx = toUnitFloat(h), jy = toUnitFloat(mix64(h));
  const float x = (float(cell % m) + jx) / float(m);
  const float y = (float(cell / m) + jy) / float(n);
  return {std::min(x, 0x1.fffffep-1f), std::min(y, 0x1.fffffep-1f)};
}

}  // namespace kousen
