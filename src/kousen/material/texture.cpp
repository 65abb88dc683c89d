#include "kousen/material/texture.h"

#include <cmath>

namespace kousen {

Rgb CheckerTexture::evaluate(const Vec2& uv) const {
  const auto cells = std::floor(uv.x * scale_) + std::floor(uv.y * scale_);
  return std::fmod(std::abs(cells), 2.0f) < 0.5f ? even_ : odd_;
}

Rgb ImageTexture::evaluate(const Vec2& uv) const {
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return Rgb{0.0f};
  const int w = image_.width, h = image_.height;
  // Texel (i, j) has its centre at ((i + ½)/w, 1 − (j + ½)/h): row 0 is the top of the image.
  const float x = uv.x * float(w) - 0.5f, y = (1 - uv.y) * float(h) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float tx = x - fx, ty = y - fy;
  auto wrap = [](float i, int n) {
    const int k = int(std::fmod(i, float(n)));
    return k < 0 ? k + n : k;
  };
  const int x0 = wrap(fx, w), x1 = wrap(fx + 1, w), y0 = wrap(fy, h), y1 = wrap(fy + 1, h);
  return (image_.at(x0, y0) * (1 - tx) + image_.at(x1, y0) * tx) * (1 - ty) +
         (image_.at(x0, y1) * (1 - tx) + image_.at(x1, y1) * tx) * ty;
}

}  // namespace kousen
