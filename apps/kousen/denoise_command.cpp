#include "denoise_command.h"

#include "exit_status.h"
#include "kousen/image/image_io.h"
#include "kousen/render/denoise.h"

namespace kousen {

int runDenoise(const DenoiseCommandOptions& o) {
  return withExitStatus([&] {
    const ImageFormat format = imageFormatFor(o.output);  // refused before the work
    LayeredImage image = readLayeredExr(o.input);
    const Image denoised = denoise(denoiseInput(image, o.input), {.threads = o.threads});
    if (format != ImageFormat::kExr) {
      writeImage(denoised, o.output);
      return 0;
    }
    for (int c = 0; c < 3; ++c) {
      const char name[2] = {"RGB"[c], 0};
      std::vector<float> values(denoised.pixels.size());
      for (size_t i = 0; i < values.size(); ++i) values[i] = denoised.pixels[i][c];
      bool replaced = false;
      for (auto& [n, v] : image.channels)
        if (n == name) v = values, replaced = true;
      if (!replaced) image.channels.emplace_back(name, std::move(values));
    }
    writeLayeredExr(image, o.output);
    return 0;
  });
}

}  // namespace kousen
