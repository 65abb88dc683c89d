#pragma once

#include <vector>

#include "kousen/math/rgb.h"
#include "kousen/math/vec.h"

namespace kousen {

// Linear RGB float pixels, row 0 at the top.
struct Image {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(size_t(w) * size_t(h)) {}
  Rgb& at(int x, int y) { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
  const Rgb& at(int x, int y) const { return pixels[size_t(y) * size_t(width) + size_t(x)]; }

  // The window [x0, x1) × [y0, y1) (within the image) as an image of its own.
  Image cropped(int x0, int y0, int x1, int y1) const {
    Image c(x1 - x0, y1 - y0);
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) c.at(x - x0, y - y0) = at(x, y);
    return c;
  }
};

}  // namespace kousen
