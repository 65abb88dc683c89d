#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "kousen/image/image.h"

namespace kousen {

// How float values become 8-bit PNG values: colours through the sRGB curve, data (normals, uv,
// depth) linearly. Either way clamped to [0, 1] first, NaN as 0, rounded to nearest.
enum class Encoding { kColour, kData };

enum class ImageFormat { kPng, kExr, kPfm };

// From the file's extension (.png, .exr, .pfm; any case). Throws InputError for others.
ImageFormat imageFormatFor(const std::filesystem::path& path);

// Writes atomically: into a temporary file beside `path`, then renamed over it, so a failed
// write never leaves a truncated image where a good one was. Throws std::runtime_error.
void writeImage(const Image& image, const std::filesystem::path& path,
                Encoding encoding = Encoding::kColour);

// The largest width or height read or written (the render resolution limit too).
constexpr int kMaxImageSide = 1 << 15;

// Reads PNG (decoded from sRGB to linear), EXR, PFM and Radiance HDR (RGBE, flat or RLE). Throws
// InputError naming the file for a missing, unreadable, malformed or truncated image, and for one
// whose header claims more pixels than the file could hold, before allocating them.
Image readImage(const std::filesystem::path& path);

// Named float channels of one size, as a multi-layer OpenEXR file holds them: "R", "G", "B" for
// the beauty image, "albedo.R", "normal.X", "depth.Z" and so on for the layers beside it.
struct LayeredImage {
  int width = 0, height = 0;
  std::vector<std::pair<std::string, std::vector<float>>> channels;
  // The channel of that name, or null.
  const std::vector<float>* find(std::string_view name) const;
  // The channels `prefix`R, G, B (or X, Y, Z) as an image; throws InputError naming `path` and
  // the first channel missing.
  Image rgb(std::string_view prefix, const std::filesystem::path& path,
            std::string_view names = "RGB") const;
};

// Writes the channels as 32-bit floats into one EXR file (ZIP-compressed), atomically.
void writeLayeredExr(const LayeredImage& image, const std::filesystem::path& path);
// Reads every channel of an EXR file as floats; throws InputError as readImage does.
LayeredImage readLayeredExr(const std::filesystem::path& path);

// Linear to 8-bit sRGB (the transfer function, rounded to nearest), and back.
uint8_t encodeSrgb8(float linear);
float decodeSrgb8(uint8_t value);
// encodeSrgb8 by table, to the same value for every float: a PNG's worth of pow() calls took
// longer than compressing it.
uint8_t encodeSrgb8Fast(float linear);

}  // namespace kousen
