#pragma once
// A feature-guided denoiser that needs neither a GPU nor trained weights: first-order regression
// on the image's features, weighted by non-local means on the colour given its variance (after
// Bitterli et al. 2016, "Nonlinearly Weighted First-order Regression for Denoising Monte Carlo
// Renderings"; docs/denoising.md says what is kept of it and what is not).

#include <vector>

#include "kousen/image/image.h"
#include "kousen/image/image_io.h"
#include "kousen/render/film.h"
#include "kousen/render/renderer.h"

namespace kousen {

// What the denoiser reads, per pixel: the colour (the mean of the samples), the variance of
// that mean, and the first hits' mean albedo, normal and depth.
struct DenoiseInput {
  Image colour, variance, albedo, normal;
  std::vector<float> depth;
};

// From a film that gathered kStatistics and kFeatures: the whole of it, or the window (of a
// --pixels render: the pixels outside it, never rendered, would bleed into it), on `threads`
// workers (0: all).
DenoiseInput denoiseInput(const Film& film, int threads = 0);
DenoiseInput denoiseInput(const Film& film, const PixelRect& window, int threads = 0);
// From a multi-layer EXR with the variance, albedo, normal and depth layers; throws
// InputError naming `path` and the first channel missing.
DenoiseInput denoiseInput(const LayeredImage& image, const std::filesystem::path& path);

// Chosen on the Cornell box, bunny-dragon and materials scenes at 16 spp (docs/denoising.md):
// a 3 × 3 patch did better than 5 × 5 or 7 × 7, and cost less.
struct DenoiseOptions {
  int radius = 5;       // of the regression's window: (2r + 1)² neighbours a pixel
  int patch = 1;        // radius of the patches that non-local means compares
  float k = 0.7f;       // how many standard deviations of noise a patch difference may be
  float ridge = 1e-3f;  // regularisation of the features' coefficients
  int threads = 0;
};

// The denoised image, never NaN or negative.
Image denoise(const DenoiseInput& input, const DenoiseOptions& options = {});

}  // namespace kousen
