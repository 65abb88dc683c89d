#pragma once

#include <cstdint>

namespace kousen {

// Rays cast, by why they were cast. Kept per thread and summed, so counting costs no atomics.
struct RayCounts {
  uint64_t camera = 0, shadow = 0, reflection = 0, refraction = 0, transparency = 0;
  // Camera rays whose ray tree reached the branch budget (not rays: not in total()).
  uint64_t truncatedTrees = 0;
  // Samples whose value was NaN or infinite, left out of the film (not rays either).
  uint64_t nonFiniteSamples = 0;

  uint64_t total() const { return camera + shadow + reflection + refraction + transparency; }
  RayCounts& operator+=(const RayCounts& o) {
    camera += o.camera, shadow += o.shadow, reflection += o.reflection;
    refraction += o.refraction, transparency += o.transparency;
    truncatedTrees += o.truncatedTrees;
    nonFiniteSamples += o.nonFiniteSamples;
    return *this;
  }
};

}  // namespace kousen
