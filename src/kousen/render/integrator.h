#pragma once
// An integrator owns the light transport: given a camera ray, it returns what the eye sees.

#include "kousen/geometry/ray.h"
#include "kousen/render/ray_counts.h"

namespace kousen {

class Integrator {
 public:
  virtual ~Integrator() = default;
  // The value carried back along a camera ray (colour, or an AOV). Must be thread-safe.
  virtual Rgb li(const Ray& cameraRay, RayCounts& counts) const = 0;
};

}  // namespace kousen
