#pragma once
// Four-lane float vectors (GCC and Clang vector extensions: SSE where the machine has it, plain
// code elsewhere) and the few operations on them the BVH's build and triangle tests share.

#include <climits>
#include <cstdint>

#include "kousen/math/vec.h"

namespace kousen {

typedef float Float4 __attribute__((vector_size(16)));
typedef int32_t Int4 __attribute__((vector_size(16)));

inline Float4 splat4(float v) { return Float4{v, v, v, v}; }
// x, y, z, and 0 in the fourth lane.
inline Float4 lanes(const Vec3& v) { return Float4{v.x, v.y, v.z, 0}; }
inline Vec3 xyz(const Float4& v) { return {v[0], v[1], v[2]}; }
inline Float4 vmin(Float4 a, Float4 b) { return a < b ? a : b; }
inline Float4 vmax(Float4 a, Float4 b) { return a > b ? a : b; }
inline Float4 vabs(Float4 v) { return Float4(Int4(v) & Int4{INT_MAX, INT_MAX, INT_MAX, INT_MAX}); }

}  // namespace kousen
