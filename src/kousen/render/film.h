#pragma once

#include <cstdint>
#include <vector>

#include "kousen/image/image.h"
#include "kousen/math/rgb.h"
#include "kousen/render/features.h"

namespace kousen {

// What a film gathers per pixel besides the sum and count of its samples (bits of Film::layers).
// kStatistics: the sum of the samples' squares, for the variance of the mean (adaptive sampling,
// the variance layer, the denoiser), and the relative error the pixel had after adaptive
// sampling's first pass (its neighbours read it). kFeatures: the sums of what each camera ray's
// first hit looks like (albedo, normal, depth), gathered with the colour from the same rays.
enum FilmLayers : unsigned { kStatistics = 1u, kFeatures = 2u };

// What a render has gathered so far: per pixel, the sum of its samples and how many there are.
// Samples are added in sample-index order, so a render that was stopped and resumed sums the
// very same values in the same order as one that ran through.
struct Film {
  int width = 0, height = 0;
  unsigned layers = 0;
  std::vector<Rgb> sum;
  std::vector<uint32_t> samples;
  // extraStride() floats a pixel: with kStatistics first the sums of squares (r, g, b) and the
  // first pass's error; then with kFeatures the sums of albedo (r, g, b), normal
  // (x, y, z) and depth.
  std::vector<float> extra;

  Film() = default;
  Film(int w, int h, unsigned layers = 0)
      : width(w),
        height(h),
        layers(layers),
        sum(size_t(w) * h),
        samples(size_t(w) * h),
        extra(size_t(w) * h * extraStride(layers)) {}

  static int extraStride(unsigned layers) {
    return (layers & kStatistics ? 4 : 0) + (layers & kFeatures ? 7 : 0);
  }
  int extraStride() const { return extraStride(layers); }
  float* extraOf(size_t pixel) { return extra.data() + pixel * size_t(extraStride()); }
  const float* extraOf(size_t pixel) const { return extra.data() + pixel * size_t(extraStride()); }

  // Adds the value of one more sample of the pixel (the caller counts it), and with kFeatures
  // its features, weighted as the value was by the filter's `weight`.
  void add(size_t pixel, const Rgb& value, const Features& features, float weight);

  // The mean of each pixel's samples; pixels with none yet are black.
  Image resolve() const;
  uint64_t totalSamples() const;

  // With kStatistics: the variance of a pixel's mean, per channel (the samples' unbiased variance
  // over their count; 0 below two samples).
  Rgb varianceOfMean(size_t pixel) const;
  // With kStatistics: the standard deviation of the pixel's mean in its noisiest channel over its
  // brightest channel's mean (or over 0.01, for dark pixels); and that error as adaptive sampling
  // recorded it when the pixel had its first pass's samples.
  float relativeError(size_t pixel) const;
  float& firstPassError(size_t pixel) { return extraOf(pixel)[3]; }
  float firstPassError(size_t pixel) const { return extraOf(pixel)[3]; }
  // With kFeatures: the means of the pixel's features.
  Features features(size_t pixel) const;
};

}  // namespace kousen
