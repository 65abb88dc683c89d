// The image readers (PNG through libpng, EXR through OpenEXR, JPEG through libjpeg, our PFM
// and Radiance HDR, and EXR again with every channel as a layer — and denoised from those, as
// `kousen denoise` does): the first byte picks the format. They may fail with an exception, never
// crash or read out of bounds.
#include <stdexcept>

#include "fuzz_input.h"
#include "kousen/image/image_io.h"
#include "kousen/render/denoise.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".png", ".exr", ".pfm", ".hdr", ".jpg", ".exr"};
  try {
    const auto file = kousen::fuzz::asFile(data + 1, size - 1, kExtensions[data[0] % 6]);
    if (data[0] % 6 < 5) {
      kousen::readImage(file);
    } else {
      const kousen::LayeredImage image = kousen::readLayeredExr(file);
      if (image.width <= 64 && image.height <= 64)  // small: the fuzzer's time is for the reader
        kousen::denoise(kousen::denoiseInput(image, file), {.threads = 1});
    }
  } catch (const std::exception&) {
  }
  return 0;
}
