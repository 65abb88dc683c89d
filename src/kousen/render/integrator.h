#pragma once
// An integrator owns the light transport: given a camera ray, it returns what the eye sees.

#include "kousen/geometry/ray.h"
#include "kousen/math/rgb.h"
#include "kousen/render/features.h"
#include "kousen/render/ray_counts.h"
#include "kousen/sampling/sampler.h"

namespace kousen {

class Integrator {
 public:
  virtual ~Integrator() = default;
  // The value carried back along a camera ray (colour, or an AOV), with `sampler` for the
  // random decisions of this sample; with `features`, also what its first hit looks like
  // (featuresAt; untouched for a miss). Must be thread-safe.
  virtual Rgb li(const Ray& cameraRay, Sampler& sampler, RayCounts& counts,
                 Features* features) const = 0;
};

}  // namespace kousen
