// The image readers (PNG through libpng, EXR through OpenEXR, JPEG through libjpeg, our PFM
// and Radiance HDR): the first byte picks the format. They may fail with an exception, never crash
// or read out of bounds.
#include <stdexcept>

#include "fuzz_input.h"
#include "kousen/image/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".png", ".exr", ".pfm", ".hdr", ".jpg"};
  try {
    kousen::readImage(kousen::fuzz::asFile(data + 1, size - 1, kExtensions[data[0] % 5]));
  } catch (const std::exception&) {
  }
  return 0;
}
