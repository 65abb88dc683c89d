#include "kousen/render/film.h"

#include <algorithm>
#include <cmath>

namespace kousen {

void Film::add(size_t pixel, const Rgb& value, const Features& features, float weight) {
  sum[pixel] += value;
  float* e = extraOf(pixel);
  if (layers & kStatistics) {
    e[0] += value.r * value.r, e[1] += value.g * value.g, e[2] += value.b * value.b;
    e += 4;
  }
  if (layers & kFeatures) {
    const Rgb a = features.albedo * weight;
    const Vec3 n = features.normal * weight;
    e[0] += a.r, e[1] += a.g, e[2] += a.b, e[3] += n.x, e[4] += n.y, e[5] += n.z;
    e[6] += features.depth * weight;
  }
}

Image Film::resolve() const {
  Image image(width, height);
  for (size_t i = 0; i < sum.size(); ++i)
    image.pixels[i] = samples[i] ? sum[i] / float(samples[i]) : Rgb{0.0f};
  return image;
}

uint64_t Film::totalSamples() const {
  uint64_t total = 0;
  for (uint32_t n : samples) total += n;
  return total;
}

Rgb Film::varianceOfMean(size_t pixel) const {
  const uint32_t n = samples[pixel];
  if (n < 2) return Rgb{0.0f};
  const float* e = extraOf(pixel);
  const Rgb mean = sum[pixel] / float(n);
  auto variance = [&](float squares, float m) {
    return std::max(0.0f, (squares / float(n) - m * m) * (float(n) / float(n - 1))) / float(n);
  };
  return {variance(e[0], mean.r), variance(e[1], mean.g), variance(e[2], mean.b)};
}

float Film::relativeError(size_t pixel) const {
  const uint32_t n = samples[pixel];
  if (!n) return kInfinity;
  const float deviation = std::sqrt(maxComponent(varianceOfMean(pixel)));
  return deviation / std::max(maxComponent(sum[pixel]) / float(n), 0.01f);
}

Features Film::features(size_t pixel) const {
  const uint32_t n = samples[pixel];
  if (!n) return {};
  const float* e = extraOf(pixel) + (layers & kStatistics ? 4 : 0);
  const float s = 1.0f / float(n);
  return {Rgb{e[0], e[1], e[2]} * s, Vec3{e[3], e[4], e[5]} * s, e[6] * s};
}

}  // namespace kousen
