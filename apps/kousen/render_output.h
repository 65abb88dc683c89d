#pragma once
// Writing a rendered image (kousen render, kousen merge): AOVs as data where the format allows,
// mapped to a documented display range in 8-bit files.

#include <filesystem>
#include <optional>

#include "kousen/image/image.h"
#include "kousen/render/aov.h"

namespace kousen {

// Atomically; the format by the extension (.png, .exr, .pfm).
void writeRenderedImage(Image image, const std::filesystem::path& path, std::optional<Aov> aov);

}  // namespace kousen
