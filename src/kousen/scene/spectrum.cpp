#include "kousen/scene/spectrum.h"

#include <algorithm>
#include <cmath>

#include "kousen/scene/cie1931.h"

namespace kousen {

Vec3 cie1931(double wavelength) {
  if (!(wavelength >= kCie1931Start && wavelength <= kCie1931End)) return Vec3{0.0f};
  const double t = (wavelength - kCie1931Start) / 5;
  const int i = std::min(int(t), kCie1931Samples - 2);
  const double w = t - i;
  Vec3 v;
  for (int c = 0; c < 3; ++c) v[c] = float((1 - w) * kCie1931[c][i] + w * kCie1931[c][i + 1]);
  return v;
}

Vec3 spectrumToLinearSrgb(const std::vector<std::pair<double, double>>& samples, bool bounded) {
  constexpr int kSteps = 1000;
  constexpr double kYNormalization = 1 / 106.7502593994140625;
  double xyz[3] = {0, 0, 0};
  for (int i = 0; i < kSteps; ++i) {
    const double x = kCie1931Start + double(i) / (kSteps - 1) * (kCie1931End - kCie1931Start);
    if (x < samples.front().first || x > samples.back().first) continue;
    const auto hi = std::upper_bound(samples.begin(), samples.end() - 1, x,
                                     [](double l, const auto& s) { return l < s.first; });
    const auto lo = hi - 1;
    const double y =
        lo->second + (hi->second - lo->second) * (x - lo->first) / (hi->first - lo->first);
    const Vec3 cmf = cie1931(x);
    for (int c = 0; c < 3; ++c) xyz[c] += double(cmf[c]) * y;
  }
  const double scale = kYNormalization * (kCie1931End - kCie1931Start) / kSteps;
  for (double& v : xyz) v *= scale;
  // XYZ to linear sRGB (D65 white), the matrix Mitsuba uses.
  const double rgb[3] = {3.240479 * xyz[0] - 1.537150 * xyz[1] - 0.498535 * xyz[2],
                         -0.969256 * xyz[0] + 1.875991 * xyz[1] + 0.041556 * xyz[2],
                         0.055648 * xyz[0] - 0.204043 * xyz[1] + 1.057311 * xyz[2]};
  Vec3 out;
  for (int c = 0; c < 3; ++c)
    out[c] = float(std::max(0.0, bounded ? std::min(1.0, rgb[c]) : rgb[c]));
  return out;
}

}  // namespace kousen
