#include "kousen/image/compare.h"

#include <cmath>
#include <stdexcept>

namespace kousen {

ImageDifference compareImages(const Image& image, const Image& reference) {
  if (image.width != reference.width || image.height != reference.height)
    throw std::invalid_argument("the images differ in size");
  ImageDifference d;
  double sum = 0;
  uint64_t channels = 0;
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    const Rgb a = image.pixels[i], b = reference.pixels[i];
    if (!isFinite(a) || !isFinite(b)) {
      ++d.nonFinite;
      continue;
    }
    bool differs = false;
    for (int c = 0; c < 3; ++c) {
      const double e = double(a[c]) - double(b[c]);
      sum += e * e;
      d.maxAbs = std::max(d.maxAbs, std::abs(e));
      differs |= e != 0;
    }
    channels += 3;
    d.differingPixels += differs;
  }
  d.rmse = channels ? std::sqrt(sum / double(channels)) : 0;
  return d;
}

}  // namespace kousen
