#pragma once

#include <vector>

#include "kousen/image/image.h"
#include "kousen/math/guided_cdf.h"
#include "kousen/math/rgb.h"
#include "kousen/math/transform.h"
#include "kousen/math/vec.h"

namespace kousen {

// Light from infinitely far away in every direction, from an equirectangular (latitude–
// longitude) image: +y is up (the image's top row), the image's centre column looks along −z.
// Sampled in proportion to luminance × sin θ, the texel's solid angle, so bright suns and
// windows are found by light sampling instead of by chance.
class EnvironmentMap {
 public:
  EnvironmentMap(Image image, float scale);

  Rgb radiance(const Vec3& direction) const { return lookup(direction).radiance; }
  float pdf(const Vec3& direction) const { return lookup(direction).pdf; }  // of sample()
  // Both at once, for a ray that escapes (direction need not be unit).
  struct Lookup {
    Rgb radiance;
    float pdf;
  };
  Lookup lookup(const Vec3& direction) const;
  struct Sample {
    Vec3 wi;  // unit, towards the environment
    Rgb radiance;
    float pdf;  // solid angle
  };
  Sample sample(const Vec2& u) const;
  // Asks for the memory sample(u) will read (on a large map, cache misses that would otherwise
  // stall the path tracer's light sample), in two steps some time apart: first its row's guide
  // and CDF around u, then, reading that guide, the texel where the search starts.
  void prefetch(const Vec2& u) const;
  void prefetchStart(const Vec2& u) const;

 private:
  // The texel a direction falls in.
  void texel(const Vec3& d, int* x, int* y) const;

  // What a sample or a lookup reads of a texel, side by side (one cache line, mostly: on a
  // large map each of them is a miss). Row y's conditional CDF over its columns and its guide
  // (GuidedCdf::find) are the texels' `cdf` and `guide` of that row.
  struct Texel {
    float cdf;
    uint32_t guide;
    float density;  // probability / the texel's (θ, φ) area: pdf = density / sin θ
    Rgb radiance;   // scaled; non-finite values are black
  };
  int width_, height_;
  GuidedCdf rows_;  // marginal over rows
  std::vector<Texel> texels_;
  // Which row and column a direction is in, without acos and atan2: rows by (1 − y)/2 (uniform
  // over the sphere), columns by a pseudo-angle of the direction about +y (monotonic in the
  // azimuth), each searched for among the rows' and columns' boundaries.
  GuidedCdf rowOf_, columnOf_;
};

// How an environment image covers the sphere: Kousen's equirectangular layout above, or
// Clarberg's equal-area octahedral mapping of a square (pbrt-v4's), +z up in its own space.
enum class EnvironmentLayout { kEquirectangular, kEqualArea };

// The environment `source` (in `layout`, placed by `worldFromLight`) resampled bilinearly into
// the equirectangular layout in world space, `height` rows by 2·height columns.
Image resampleToEquirect(const Image& source, EnvironmentLayout layout,
                         const Transform& worldFromLight, int height);

}  // namespace kousen
