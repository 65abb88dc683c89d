#include "render_output.h"

#include <algorithm>

#include "kousen/image/image_io.h"

namespace kousen {

namespace {

// 8-bit files cannot hold the raw AOV ranges, so they get a documented mapping.
Image forDisplay(Image image, std::optional<Aov> aov) {
  if (aov == Aov::kNormal) {
    for (Rgb& p : image.pixels)
      if (p != Rgb{0.0f}) p = (p + Rgb{1.0f}) * 0.5f;
  } else if (aov == Aov::kDepth) {
    float far = 0;
    for (const Rgb& p : image.pixels) far = std::max(far, p.r);
    if (far > 0)
      for (Rgb& p : image.pixels) p = p / far;
  }
  return image;
}

}  // namespace

void writeRenderedImage(Image image, const std::filesystem::path& path, std::optional<Aov> aov) {
  writeImage(imageFormatFor(path) == ImageFormat::kPng ? forDisplay(std::move(image), aov) : image,
             path, aov && aovIsData(*aov) ? Encoding::kData : Encoding::kColour);
}

}  // namespace kousen
