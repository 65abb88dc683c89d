#include "kousen/render/denoise.h"

// The vector-extension helpers below are internal to this file, so no call crosses an ABI
// boundary; builds without AVX (the sanitizer builds) would otherwise warn that one might.
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wunknown-warning-option"
#pragma clang diagnostic ignored "-Wpsabi"
#elif defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

// GCC keeps the fit's sums in registers only with these loops unrolled; Clang unrolls them by
// itself (and warns where a bound depends on an outer index).
#if defined(__GNUC__) && !defined(__clang__)
#define KOUSEN_PRAGMA(text) _Pragma(#text)
#define KOUSEN_UNROLL(n) KOUSEN_PRAGMA(GCC unroll n)
#else
#define KOUSEN_UNROLL(n)
#endif

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>

#include "kousen/util/error.h"
#include "kousen/util/parallel.h"

namespace kousen {

namespace {

constexpr int kFeatureCount = 7;                 // albedo r, g, b; normal x, y, z; depth
constexpr int kX = kFeatureCount + 1;            // and the constant
constexpr int kMatrix = kX * (kX + 1) / 2;       // the upper triangle of XᵀWX
constexpr int kAccumulators = kMatrix + 3 * kX;  // and XᵀWy for r, g, b
// A worker's tile: its weights to every neighbour (121 × 8 × 128 floats) stay in the cache.
constexpr int kBand = 8, kColumns = 128;

// e^−d for d ≥ 0 to about 1e-5, by 2^x from its integer part and a polynomial (a call to exp per
// neighbour was most of the filter's time; this one vectorises).
inline float expNegative(float d) {
  // e^−d = 2^−t = 2^−whole · 2^−f; NaN (from a file's NaN) as far as can be.
  const float t = (d < 80.0f ? d : 80.0f) * 1.44269504f;
  const int whole = int(t);
  const float f = -(t - float(whole));
  const float p = 1 + f * (0.69314718f + f * (0.24022651f + f * (0.05550411f + f * 0.00961813f)));
  return p * std::bit_cast<float>((127 - whole) << 23);
}

// Eight floats, one for each of eight neighbouring pixels of a row (GCC's and Clang's vector
// extension): the regression's sums stay in registers while a pixel's neighbours are visited.
using V8 = float __attribute__((vector_size(32)));
constexpr int kLanes = 8;

inline V8 load(const float* p) {
  V8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// The intercepts of eight weighted least-squares fits at once, one a lane, whose normal equations
// `acc` holds (XᵀWX's upper triangle, then XᵀWy per channel), with a ridge on the features: by
// Cholesky, in float, the eight pixels' arithmetic side by side (one pixel's dependent double
// chains took longer than gathering its sums). A lane whose system cannot be factored gives the
// weighted mean.
std::array<V8, 3> solve(const V8* acc, float ridge) {
  V8 a[kX][kX];
  for (int r = 0, m = 0; r < kX; ++r)
    for (int c = r; c < kX; ++c, ++m) a[r][c] = a[c][r] = acc[m];
  const V8 total = a[0][0];
  for (int r = 1; r < kX; ++r) a[r][r] += ridge * total;
  V8 inverse[kX];
  V8 failed = {};  // 1 in the lanes that fall back
  for (int j = 0; j < kX; ++j) {
    V8 d = a[j][j];
    for (int k = 0; k < j; ++k) d -= a[j][k] * a[j][k];
    for (int l = 0; l < kLanes; ++l) {
      const bool ok = d[l] > 1e-6f * total[l];
      failed[l] = ok ? failed[l] : 1.0f;
      inverse[j][l] = ok ? 1 / std::sqrt(d[l]) : 0.0f;
    }
    for (int i = j + 1; i < kX; ++i) {
      V8 s = a[i][j];
      for (int k = 0; k < j; ++k) s -= a[i][k] * a[j][k];
      a[i][j] = s * inverse[j];
    }
  }
  std::array<V8, 3> out;
  for (int c = 0; c < 3; ++c) {
    V8 y[kX];
    for (int i = 0; i < kX; ++i) {
      V8 s = acc[kMatrix + c * kX + i];
      for (int k = 0; k < i; ++k) s -= a[i][k] * y[k];
      y[i] = s * inverse[i];
    }
    for (int i = kX - 1; i >= 0; --i) {
      V8 s = y[i];
      for (int k = i + 1; k < kX; ++k) s -= a[k][i] * y[k];
      y[i] = s * inverse[i];
    }
    const V8 mean = acc[kMatrix + c * kX] / total;
    out[c] = y[0] * (1.0f - failed) + mean * failed;
  }
  return out;
}

// An image's channel copied into a larger plane with `pad` pixels on every side (the edge
// repeated), its width rounded up to whole vectors, so that neighbours and patches need no
// bounds checks. Filled row by row in parallel, without zeroing first.
struct Padded {
  int pad, width, height;  // width and height of the padded plane
  std::unique_ptr<float[]> data;
  // value(i): the channel at pixel i of the w × h image.
  template <class F>
  Padded(int w, int h, int pad_, int threads, const F& value)
      : pad(pad_),
        width((w + kLanes - 1) / kLanes * kLanes + 2 * pad_),
        height(h + 2 * pad_),
        data(new float[size_t(width) * size_t(height)]) {
    parallelFor(size_t(height), 16, threads, [&](size_t begin, size_t end) {
      for (size_t y = begin; y != end; ++y) {
        const size_t row = size_t(std::clamp(int(y) - pad, 0, h - 1)) * size_t(w);
        float* out = &data[y * size_t(width)];
        for (int x = 0; x < width; ++x) out[x] = value(row + size_t(std::clamp(x - pad, 0, w - 1)));
      }
    });
  }
  // Pixel (x, y) of the image.
  const float* at(int x, int y) const { return &data[size_t(y + pad) * width + size_t(x + pad)]; }
};

// 1 / the standard deviation of value(i) over n pixels (0 for a constant): the features are
// divided by theirs, so that one ridge suits them all (a scene's depths may be millimetres or
// kilometres).
template <class F>
float inverseDeviation(size_t n, const F& value) {
  double sum = 0, squares = 0;
  for (size_t i = 0; i < n; ++i) {
    const double v = value(i);
    sum += v, squares += v * v;
  }
  const double mean = sum / double(n), variance = std::max(0.0, squares / double(n) - mean * mean);
  return variance > 1e-12 ? float(1 / std::sqrt(variance)) : 0.0f;
}

// The image filtered: at each pixel, the weighted least-squares fit of the colour to the
// features over the (2r + 1)² window about it, each neighbour weighted by how alike the patches
// about the two pixels are in colour, given their noise (non-local means with the variance
// cancelled, Rousselle et al. 2012); the fit's value at the pixel is the result.
Image filter(const DenoiseInput& in, const DenoiseOptions& o) {
  const int w = in.colour.width, h = in.colour.height, r = o.radius, f = o.patch, pad = r + f;
  const int wr = (w + kLanes - 1) / kLanes * kLanes;  // columns in whole vectors
  const float k2 = o.k * o.k, norm = 1.0f / float(3 * (2 * f + 1) * (2 * f + 1));
  const size_t n = in.colour.pixels.size();
  std::vector<Padded> g, v, x;
  for (int c = 0; c < 3; ++c) {
    g.emplace_back(w, h, pad, o.threads, [&](size_t i) { return in.colour.pixels[i][c]; });
    v.emplace_back(w, h, pad, o.threads, [&](size_t i) { return in.variance.pixels[i][c]; });
  }
  for (const Image* image : {&in.albedo, &in.normal})
    for (int c = 0; c < 3; ++c) {
      const float scale = inverseDeviation(n, [&](size_t i) { return image->pixels[i][c]; });
      x.emplace_back(w, h, pad, o.threads, [&](size_t i) { return image->pixels[i][c] * scale; });
    }
  const float scale = inverseDeviation(n, [&](size_t i) { return in.depth[i]; });
  x.emplace_back(w, h, pad, o.threads, [&](size_t i) { return in.depth[i] * scale; });
  const int offsets = (2 * r + 1) * (2 * r + 1);
  Image out(w, h);
  const int tilesX = (wr + kColumns - 1) / kColumns, tilesY = (h + kBand - 1) / kBand;
  parallelFor(size_t(tilesX) * size_t(tilesY), 1, o.threads, [&](size_t begin, size_t end) {
    const int rows = kBand + 2 * f, span = kColumns + 2 * f;
    std::vector<float> term(static_cast<size_t>(span)), boxed(size_t(rows) * kColumns);
    std::vector<float> weights(size_t(offsets) * kBand * kColumns);
    for (size_t tile = begin; tile != end; ++tile) {
      const int y0 = int(tile / size_t(tilesX)) * kBand, y1 = std::min(h, y0 + kBand);
      const int x0 = int(tile % size_t(tilesX)) * kColumns, x1 = std::min(wr, x0 + kColumns);
      const int tw = x1 - x0;
      // The weight of every pixel of the tile to its neighbour at each offset.
      for (int oy = -r, o = 0; oy <= r; ++oy)
        for (int ox = -r; ox <= r; ++ox, ++o) {
          // The distance term at every pixel u of the tile's rows and columns, f more on each
          // side (colour at u against colour at u + offset), summed over the patch's columns.
          for (int row = 0; row < (y1 - y0) + 2 * f; ++row) {
            const int y = y0 - f + row;
            float* __restrict t = term.data();
            for (int i = 0; i < tw + 2 * f; ++i) t[i] = 0;
            for (int c = 0; c < 3; ++c) {
              const float* __restrict gi = g[c].at(x0 - f, y);
              const float* __restrict gj = g[c].at(x0 - f + ox, y + oy);
              const float* __restrict vi = v[c].at(x0 - f, y);
              const float* __restrict vj = v[c].at(x0 - f + ox, y + oy);
              for (int i = 0; i < tw + 2 * f; ++i) {
                const float d = gi[i] - gj[i];
                // Capped: a patch that far off weighs e^-68 at most anyway, and the running
                // sums below must not lose the small distances beside a huge one.
                t[i] += std::min(1e4f, (d * d - (vi[i] + std::min(vi[i], vj[i]))) /
                                           (1e-10f + k2 * (vi[i] + vj[i])));
              }
            }
            float* __restrict b = &boxed[size_t(row) * kColumns];
            for (int i = 0; i < tw; ++i) b[i] = 0;
            for (int k = 0; k <= 2 * f; ++k)
              for (int i = 0; i < tw; ++i) b[i] += t[i + k];
          }
          // Over the patch's rows (a running sum down the tile), as a weight.
          float* column = &weights[size_t(o) * kBand * kColumns];
          for (int i = 0; i < tw; ++i) column[i] = 0;
          for (int k = 0; k <= 2 * f; ++k)
            for (int i = 0; i < tw; ++i) column[i] += boxed[size_t(k) * kColumns + i];
          for (int y = y0 + 1; y < y1; ++y) {
            float* __restrict wt = &weights[(size_t(o) * kBand + size_t(y - y0)) * kColumns];
            const float* above = wt - kColumns;
            const float* in = &boxed[size_t(y - y0 + 2 * f) * kColumns];
            const float* outRow = &boxed[size_t(y - y0 - 1) * kColumns];
            for (int i = 0; i < tw; ++i) wt[i] = above[i] + in[i] - outRow[i];
          }
          for (int y = y0; y < y1; ++y) {
            float* __restrict wt = &weights[(size_t(o) * kBand + size_t(y - y0)) * kColumns];
            // Neighbours outside the image (and the columns past it) weigh nothing.
            const bool rowInside = y + oy >= 0 && y + oy < h;
            const int xa = rowInside ? std::clamp(-ox - x0, 0, tw) : 0;
            const int xb = rowInside ? std::clamp(std::min(w, w - ox) - x0, xa, tw) : 0;
            for (int i = 0; i < xa; ++i) wt[i] = 0;
            // (A NaN distance stays NaN here, and expNegative takes it as far.)
            for (int i = xa; i < xb; ++i) wt[i] = expNegative(std::max(wt[i] * norm, 0.0f));
            for (int i = xb; i < tw; ++i) wt[i] = 0;
          }
        }
      // The fit's sums for eight pixels at a time, over their neighbours.
      for (int y = y0; y < y1; ++y)
        for (int px = x0; px < std::min(x1, w); px += kLanes) {
          V8 acc[kAccumulators] = {};
          std::array<V8, kFeatureCount> centre;
          for (int k = 0; k < kFeatureCount; ++k) centre[k] = load(x[k].at(px, y));
          for (int oy = -r, o = 0; oy <= r; ++oy)
            for (int ox = -r; ox <= r; ++ox, ++o) {
              const V8 wt =
                  load(&weights[(size_t(o) * kBand + size_t(y - y0)) * kColumns + (px - x0)]);
              // The neighbour's features relative to the pixel's, and those weighted (the
              // constant first).
              V8 xs[kX], wx[kX];
              wx[0] = wt;
              KOUSEN_UNROLL(16)
              for (int k = 1; k < kX; ++k) {
                xs[k] = load(x[k - 1].at(px + ox, y + oy)) - centre[k - 1];
                wx[k] = wt * xs[k];
              }
              acc[0] += wt;
              int m = 1;
              KOUSEN_UNROLL(16)
              for (int a = 0; a < kX; ++a) KOUSEN_UNROLL(16)
              for (int b = std::max(a, 1); b < kX; ++b, ++m) acc[m] += wx[a] * xs[b];
              KOUSEN_UNROLL(4)
              for (int c = 0; c < 3; ++c) {
                const V8 value = load(g[c].at(px + ox, y + oy));
                KOUSEN_UNROLL(16)
                for (int a = 0; a < kX; ++a) acc[kMatrix + c * kX + a] += wx[a] * value;
              }
            }
          const std::array<V8, 3> fit = solve(acc, o.ridge);
          for (int lane = 0; lane < kLanes && px + lane < w; ++lane)
            out.at(px + lane, y) = {fit[0][lane], fit[1][lane], fit[2][lane]};
        }
    }
  });
  return out;
}

}  // namespace

DenoiseInput denoiseInput(const Film& film, const PixelRect& window, int threads) {
  if ((film.layers & (kStatistics | kFeatures)) != (kStatistics | kFeatures))
    throw std::logic_error("denoiseInput: the film lacks statistics or features");
  const int w = window.x1 - window.x0, h = window.y1 - window.y0;
  const Image none(w, h);
  DenoiseInput in{none, none, none, none, std::vector<float>(size_t(w) * size_t(h))};
  parallelFor(size_t(h), 8, threads, [&](size_t begin, size_t end) {
    for (size_t y = begin; y != end; ++y)
      for (int x = 0; x < w; ++x) {
        const size_t i = (size_t(window.y0) + y) * size_t(film.width) + size_t(window.x0 + x);
        const size_t o = y * size_t(w) + size_t(x);
        in.colour.pixels[o] = film.samples[i] ? film.sum[i] / float(film.samples[i]) : Rgb{0.0f};
        in.variance.pixels[o] = film.varianceOfMean(i);
        const Features f = film.features(i);
        in.albedo.pixels[o] = f.albedo;
        in.normal.pixels[o] = {f.normal.x, f.normal.y, f.normal.z};
        in.depth[o] = f.depth;
      }
  });
  return in;
}

DenoiseInput denoiseInput(const Film& film, int threads) {
  return denoiseInput(film, {0, 0, film.width, film.height}, threads);
}

DenoiseInput denoiseInput(const LayeredImage& image, const std::filesystem::path& path) {
  const std::vector<float>* depth = image.find("depth.Z");
  DenoiseInput in{image.rgb("", path),
                  image.rgb("variance.", path),
                  image.rgb("albedo.", path),
                  image.rgb("normal.", path, "XYZ"),
                  {}};
  if (!depth) throw InputError(fmt::format("{}: has no channel depth.Z", path.string()));
  in.depth = *depth;
  // A variance is never negative (nor NaN): a file's are taken as 0 then.
  for (Rgb& v : in.variance.pixels)
    for (int c = 0; c < 3; ++c) v[c] = v[c] > 0 ? v[c] : 0.0f;
  return in;
}

Image denoise(const DenoiseInput& in, const DenoiseOptions& o) {
  Image out = filter(in, o);
  for (size_t i = 0; i < out.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      // A fit that went astray gives the noisy mean back rather than a NaN.
      float& v = out.pixels[i][c];
      v = std::max(0.0f, std::isfinite(v) ? v : in.colour.pixels[i][c]);
    }
  return out;
}

}  // namespace kousen
