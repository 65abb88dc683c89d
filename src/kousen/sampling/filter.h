#pragma once

#include <string>
#include <vector>

#include "kousen/math/guided_cdf.h"
#include "kousen/math/vec.h"
#include "kousen/util/names.h"

namespace kousen {

// A pixel reconstruction filter, applied by importance sampling it: each sample's offset from
// the pixel centre is drawn with density ∝ |f| (so samples reach into the neighbours' area)
// and its value is weighted by sign(f)·∫|f|/∫f, which is 1 for filters that are never
// negative. The pixel, the mean of its weighted samples, estimates ∫f·L / ∫f. Separable:
// f(x, y) = f₁(x)·f₁(y) on [−radius, radius]².
class PixelFilter {
 public:
  enum class Kind { kBox, kTent, kGaussian, kMitchell };
  PixelFilter() : PixelFilter(Kind::kBox, 0.5f) {}
  PixelFilter(Kind kind, float radius);

  // Offset from the pixel centre and weight for the stratified point u ∈ [0,1)².
  struct Sample {
    Vec2 offset;
    float weight;
  };
  Sample sample(const Vec2& u) const;
  float evaluate1D(float x) const;  // f₁
  Kind kind() const { return kind_; }
  float radius() const { return radius_; }
  // The box of radius ½ is the plain pixel average: offsets are u − ½ exactly.
  bool isPixelBox() const { return kind_ == Kind::kBox && radius_ == 0.5f; }

  // Each filter's usual radius: the box of one pixel, tent 1, Gaussian 1.5, Mitchell 2.
  static float usualRadius(Kind kind);

 private:
  float sample1D(float u, float* sign) const;

  Kind kind_;
  float radius_;
  float weightScale_ = 1;  // ∫|f₁| / ∫f₁
  GuidedCdf cdf_;          // of |f₁| over equal bins of [−radius, radius]
};

template <>
struct Names<PixelFilter::Kind> {
  using K = PixelFilter::Kind;
  static constexpr std::string_view kWhat = "filter";
  static constexpr std::array<std::pair<std::string_view, K>, 4> kAll{{{"box", K::kBox},
                                                                       {"tent", K::kTent},
                                                                       {"gaussian", K::kGaussian},
                                                                       {"mitchell", K::kMitchell}}};
};

}  // namespace kousen
