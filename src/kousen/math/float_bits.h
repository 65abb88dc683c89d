#pragma once
// Floating-point error analysis helpers (Higham's gamma_n bound and ulp stepping), used to
// bound the error of computed hit points so that spawned rays never re-hit their surface.

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace kousen {

inline constexpr float kMachineEpsilon = std::numeric_limits<float>::epsilon() * 0.5f;

// Bound on the relative error of n chained roundings: |err| <= gamma(n) * |exact|.
constexpr float gamma(int n) { return (n * kMachineEpsilon) / (1 - n * kMachineEpsilon); }

inline float nextFloatUp(float v) {
  if (std::isinf(v) && v > 0) return v;
  if (v == -0.0f) v = 0.0f;
  uint32_t bits = std::bit_cast<uint32_t>(v);
  bits = v >= 0 ? bits + 1 : bits - 1;
  return std::bit_cast<float>(bits);
}

inline float nextFloatDown(float v) {
  if (std::isinf(v) && v < 0) return v;
  if (v == 0.0f) v = -0.0f;
  uint32_t bits = std::bit_cast<uint32_t>(v);
  bits = v > 0 ? bits - 1 : bits + 1;
  return std::bit_cast<float>(bits);
}

}  // namespace kousen
