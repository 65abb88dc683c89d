#include "kousen/render/film.h"

namespace kousen {

Image Film::resolve() const {
  Image image(width, height);
  for (size_t i = 0; i < sum.size(); ++i)
    image.pixels[i] = samples[i] ? sum[i] / float(samples[i]) : Rgb{0.0f};
  return image;
}

uint64_t Film::totalSamples() const {
  uint64_t total = 0;
  for (uint32_t n : samples) total += n;
  return total;
}

}  // namespace kousen
