#include "kousen/light/environment.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kousen/math/cos_sin.h"

namespace kousen {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// A pseudo-angle of the 2D vector (x, y): a function of its angle in [0, 2π) that rises from 0
// to 4 (a quarter turn each), with one division where atan2 takes a series. NaN for (0, 0).
template <class T>
T diamondAngle(T x, T y) {
  if (y >= 0) return x >= 0 ? y / (x + y) : 1 - x / (y - x);
  return x < 0 ? 2 - y / (-x - y) : 3 + x / (x - y);
}

// u rescaled into [0, 1) within the interval [lo, hi) it fell in, for reuse.
float remainder(float u, float lo, float hi) {
  return hi > lo ? std::min((u - lo) / (hi - lo), 0.99999994f) : 0.5f;
}

}  // namespace

EnvironmentMap::EnvironmentMap(Image image, float scale)
    : width_(image.width), height_(image.height), texels_(size_t(image.width) * image.height) {
  const int w = width_, h = height_;
  // Sums in double, normalized before they become floats: a float EXR may hold values near
  // FLT_MAX, whose sums a float could not represent.
  std::vector<double> weight(size_t(w) * h), rowSum(h);
  double total = 0;
  for (int y = 0; y < h; ++y) {
    const double sinTheta = std::sin(kPi * (y + 0.5) / double(h));
    for (int x = 0; x < w; ++x) {
      const Rgb c = image.at(x, y);
      weight[size_t(y) * w + x] = isFinite(c) ? std::max(0.0, double(luminance(c))) * sinTheta : 0;
      rowSum[y] += weight[size_t(y) * w + x];
      texels_[size_t(y) * w + x].radiance = isFinite(c) ? c * scale : Rgb{0.0f};
    }
    total += rowSum[y];
  }
  // A texel's (θ, φ) area is (π/h)(2π/w), its solid angle that times sin θ.
  const double perArea = double(w) * double(h) / (2 * double(kPi) * double(kPi));
  double rows = 0;
  std::vector<float> rowCdf(h);
  for (int y = 0; y < h; ++y) {
    Texel* row = &texels_[size_t(y) * w];
    double run = 0;
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * w + x;
      run += weight[i];
      row[x].cdf = rowSum[y] > 0 ? float(run / rowSum[y]) : float(x + 1) / float(w);
      const double p = total > 0 ? weight[i] / total : 1.0 / double(size_t(w) * h);
      row[x].density = float(p * perArea);
    }
    GuidedCdf::fillGuide(
        uint32_t(w), [&](uint32_t x) { return row[x].cdf; },
        [&](uint32_t k, uint32_t x) { row[k].guide = x; });
    rows += rowSum[y];
    rowCdf[y] = total > 0 ? float(rows / total) : float(y + 1) / float(h);
  }
  rowCdf.back() = 1;
  rows_ = GuidedCdf(std::move(rowCdf));
  // Row y's directions have (1 − cos θ)/2 in [(1 − cos πy/h)/2, (1 − cos π(y + 1)/h)/2); column
  // x's have the pseudo-angle of φ + π in [that of 2πx/w, that of 2π(x + 1)/w), in quarter turns.
  std::vector<float> rowEnds(h), columnEnds(w);
  for (int y = 0; y < h; ++y) rowEnds[y] = float((1 - std::cos(kPi * double(y + 1) / h)) / 2);
  for (int x = 0; x < w; ++x) {
    const double a = 2 * double(kPi) * double(x + 1) / w;
    columnEnds[x] = float(diamondAngle(std::cos(a), std::sin(a)) / 4);
  }
  rowEnds.back() = columnEnds.back() = 1;
  rowOf_ = GuidedCdf(std::move(rowEnds));
  columnOf_ = GuidedCdf(std::move(columnEnds));
}

void EnvironmentMap::texel(const Vec3& d, int* x, int* y) const {
  const float ny = d.y / length(d);
  *y = int(rowOf_.find(std::clamp((1 - ny) * 0.5f, 0.0f, 1.0f)));
  // φ = atan2(x, −z) is 0 looking along −z, the image's centre; φ + π is the angle of (z, −x).
  const float turn = diamondAngle(d.z, -d.x) * 0.25f;
  *x = int(columnOf_.find(turn >= 0 ? turn : 0.5f));  // NaN at the poles: any column will do
}

EnvironmentMap::Sample EnvironmentMap::sample(const Vec2& uv) const {
  const int w = width_, h = height_;
  float v = uv.x, u = uv.y;
  const uint32_t y = rows_.find(v);
  v = remainder(v, rows_.lower(y), rows_[y]);
  const Texel* row = &texels_[size_t(y) * w];
  const uint32_t x = GuidedCdf::find(
      u, uint32_t(w), [&](uint32_t i) { return row[i].cdf; },
      [&](uint32_t k) { return row[k].guide; });
  u = remainder(u, x ? row[x - 1].cdf : 0.0f, row[x].cdf);
  // A uniform point within the texel (the rescaled remainders of u and v): θ = π(y + v)/h and
  // φ + π = 2π(x + u)/w, whose cosines and sines cosSinTurn gives without libm.
  const Vec2 theta = cosSinTurn((float(y) + v) / float(2 * h));
  const Vec2 phiTurned = cosSinTurn((float(x) + u) / float(w));  // (−cos φ, −sin φ)
  const float sinTheta = theta.y;
  const Vec3 wi{-sinTheta * phiTurned.y, theta.x, sinTheta * phiTurned.x};
  return {wi, row[x].radiance, sinTheta > 0 ? row[x].density / sinTheta : 0};
}

void EnvironmentMap::prefetch(const Vec2& u) const {
  const uint32_t y = rows_.find(u.x);
  const uint32_t k = std::min(uint32_t(std::max(u.y, 0.0f) * float(width_)), uint32_t(width_ - 1));
  __builtin_prefetch(&texels_[size_t(y) * width_ + k]);
}

void EnvironmentMap::prefetchStart(const Vec2& u) const {
  const uint32_t y = rows_.find(u.x);
  const uint32_t k = std::min(uint32_t(std::max(u.y, 0.0f) * float(width_)), uint32_t(width_ - 1));
  __builtin_prefetch(&texels_[size_t(y) * width_ + texels_[size_t(y) * width_ + k].guide]);
}

EnvironmentMap::Lookup EnvironmentMap::lookup(const Vec3& direction) const {
  int x, y;
  texel(direction, &x, &y);
  const Vec3 n = normalize(direction);
  // From x and z rather than as √(1 − y²), which cancels near the poles.
  const float sinTheta = std::sqrt(n.x * n.x + n.z * n.z);
  const Texel& t = texels_[size_t(y) * width_ + x];
  return {t.radiance, sinTheta > 0 ? t.density / sinTheta : 0};
}

namespace {

// Clarberg's mapping of the unit sphere onto [0, 1]² (as pbrt-v4 uses it): the octants of
// the sphere onto the triangles of an octahedron unfolded into the square, preserving area.
Vec2 equalAreaSquare(const Vec3& d) {
  const float x = std::abs(d.x), y = std::abs(d.y), z = std::abs(d.z);
  const float r = std::sqrt(std::max(0.0f, 1 - z));
  const float a = std::max(x, y), b = a == 0 ? 0 : std::min(x, y) / a;
  float phi = std::atan(b) * 2 / kPi;
  if (x < y) phi = 1 - phi;
  float v = phi * r, u = r - v;
  if (d.z < 0) {
    std::swap(u, v);
    u = 1 - u, v = 1 - v;
  }
  return {0.5f * (std::copysign(u, d.x) + 1), 0.5f * (std::copysign(v, d.y) + 1)};
}

}  // namespace

Image resampleToEquirect(const Image& source, EnvironmentLayout layout,
                         const Transform& worldFromLight, int height) {
  const Transform lightFromWorld = worldFromLight.inverse();
  Image out(2 * height, height);
  const int w = source.width, h = source.height;
  for (int row = 0; row < height; ++row)
    for (int column = 0; column < 2 * height; ++column) {
      const float theta = kPi * (float(row) + 0.5f) / float(height),
                  phi = 2 * kPi * (float(column) + 0.5f) / float(2 * height) - kPi;
      const Vec3 world{std::sin(theta) * std::sin(phi), std::cos(theta),
                       -std::sin(theta) * std::cos(phi)};
      const Vec3 l = normalize(lightFromWorld.vector(world));
      Vec2 uv;
      if (layout == EnvironmentLayout::kEqualArea) {
        uv = equalAreaSquare(l);
      } else {
        uv = {(std::atan2(l.x, -l.z) + kPi) / (2 * kPi),
              std::acos(std::clamp(l.y, -1.0f, 1.0f)) / kPi};
      }
      // Bilinear between texel centres; equirectangular columns wrap around, the rest clamp.
      const bool wrap = layout == EnvironmentLayout::kEquirectangular;
      const float fx = uv.x * float(w) - 0.5f, fy = uv.y * float(h) - 0.5f;
      const int ix = int(std::floor(fx));
      const int x0 = wrap ? (ix % w + w) % w : std::clamp(ix, 0, w - 1);
      const int x1 = wrap ? (x0 + 1) % w : std::min(x0 + 1, w - 1);
      const int y0 = std::clamp(int(std::floor(fy)), 0, h - 1), y1 = std::min(y0 + 1, h - 1);
      const float tx = wrap ? fx - float(ix) : std::clamp(fx - float(x0), 0.0f, 1.0f);
      const float wy = std::clamp(fy - float(y0), 0.0f, 1.0f);
      out.at(column, row) = (source.at(x0, y0) * (1 - tx) + source.at(x1, y0) * tx) * (1 - wy) +
                            (source.at(x0, y1) * (1 - tx) + source.at(x1, y1) * tx) * wy;
    }
  return out;
}

}  // namespace kousen
