#pragma once

#include "kousen/image/image.h"
#include "kousen/math/rgb.h"
#include "kousen/math/vec.h"

namespace kousen {

// A colour that varies over a surface, looked up by the hit's (u, v).
class Texture {
 public:
  virtual ~Texture() = default;
  virtual Rgb evaluate(const Vec2& uv) const = 0;
};

// Squares of side 1/scale in uv, alternating `even` and `odd` (u and v each counted from 0).
class CheckerTexture final : public Texture {
 public:
  CheckerTexture(const Rgb& even, const Rgb& odd, float scale)
      : even_(even), odd_(odd), scale_(scale) {}
  Rgb evaluate(const Vec2& uv) const override;

 private:
  Rgb even_, odd_;
  float scale_;
};

// An image over uv ∈ [0, 1)² (v up: v = 0 is the image's bottom row), repeated outside it,
// with bilinear filtering between texel centres. Linear RGB (PNG is decoded from sRGB).
class ImageTexture final : public Texture {
 public:
  explicit ImageTexture(Image image) : image_(std::move(image)) {}
  Rgb evaluate(const Vec2& uv) const override;

 private:
  Image image_;
};

}  // namespace kousen
