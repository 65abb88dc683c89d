#pragma once

#include <string>

namespace kousen {

struct DenoiseCommandOptions {
  std::string input, output;
  int threads = 0;
};

// `kousen denoise in.exr -o out.exr`: denoises a multi-layer EXR that has the variance, albedo,
// normal and depth layers. An EXR output keeps the input's other channels, with R, G, B
// denoised. Returns the exit status (2 naming the file and a missing channel).
int runDenoise(const DenoiseCommandOptions& options);

}  // namespace kousen
