#pragma once

#include <cstdint>

#include "kousen/math/vec.h"

namespace kousen {

// Where in its pixel sample `index` of `count` lies, in [0,1)². One sample is the pixel centre,
// as in the lecture. More are stratified and jittered: the pixel is cut into an m × n grid
// (m·n ≥ count, as square as possible), a hashed permutation of the cells, randomly rotated,
// picks `count` of them, and each sample is uniform within its cell. Every sample is uniformly
// distributed over the pixel, so the pixel average is unbiased; a pure function of its arguments,
// so images are the same on any number of threads.
Vec2 pixelSample(uint32_t index, uint32_t count, uint64_t pixelSeed);

// A bijection of [0, n) chosen by `seed` (cycle-walking an invertible hash on the next power of
// two).
uint32_t permute(uint32_t i, uint32_t n, uint64_t seed);

}  // namespace kousen
