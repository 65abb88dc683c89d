#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

namespace kousen {

// Larger numbers in a scene are refused: squared in single precision they would overflow.
inline constexpr float kMaxMagnitude = 1e18f;

// What a render may ask for. The defaults keep a typo ("spp": 1e9) or a hostile scene from
// running for days or eating the machine; a user who means it raises one with `--limit`.
struct Limits {
  uint64_t memoryBytes = std::numeric_limits<uint64_t>::max();  // --max-memory
  int resolution = 1 << 15;                                     // width and height, each
  int spp = 1 << 20;                                            // samples per pixel
  int depth = 1000;                                             // max_depth of the ray tree
  int rayTree = 1 << 14;  // secondary rays one camera ray may spawn (Whitted)

  // Applies "name=value" (resolution, spp, depth, ray-tree). Throws InputError naming the
  // problem for an unknown name or a value that is not a positive integer in range.
  void set(std::string_view assignment);
  // "raise it with --limit spp=N": the hint the messages of a refused setting end with.
  static std::string hint(std::string_view name);
};

}  // namespace kousen
