#pragma once

#include <cstdint>

#include "kousen/image/image.h"

namespace kousen {

// How far an image is from a reference, over all channels of all pixels.
struct ImageDifference {
  double rmse = 0;               // root of the mean squared channel difference
  double maxAbs = 0;             // largest channel difference
  uint64_t differingPixels = 0;  // pixels with any channel differing
  uint64_t nonFinite = 0;        // pixels with a NaN or infinite channel in either image
};

// The images must have the same size (throws std::invalid_argument otherwise). Non-finite
// channels are counted, not summed: one NaN must not hide how close the rest is.
ImageDifference compareImages(const Image& image, const Image& reference);

}  // namespace kousen
