#pragma once

#include <cstdint>
#include <vector>

#include "kousen/image/image.h"
#include "kousen/math/rgb.h"

namespace kousen {

// What a render has gathered so far: per pixel, the sum of its samples and how many there are.
// Samples are added in sample-index order, so a render that was stopped and resumed sums the
// very same values in the same order as one that ran through.
struct Film {
  int width = 0, height = 0;
  std::vector<Rgb> sum;
  std::vector<uint32_t> samples;

  Film() = default;
  Film(int w, int h) : width(w), height(h), sum(size_t(w) * h), samples(size_t(w) * h) {}

  // The mean of each pixel's samples; pixels with none yet are black.
  Image resolve() const;
  uint64_t totalSamples() const;
};

}  // namespace kousen
