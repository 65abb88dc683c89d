#pragma once
// Counter-based randomness: every random number is a pure function of (pixel, sample, dimension,
// seed), so images do not depend on thread scheduling and renders can be split or resumed.

#include <cstdint>

namespace kousen {

// 64-bit finalizer (splitmix64): a bijection with full avalanche.
constexpr uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

constexpr uint64_t hashCombine(uint64_t h, uint64_t v) { return mix64(h ^ mix64(v)); }

// Uniform float in [0, 1) from the top 24 bits of a hash.
constexpr float toUnitFloat(uint64_t h) { return float(h >> 40) * 0x1.0p-24f; }

}  // namespace kousen
