#pragma once
// What a camera ray's first hit looks like, beside its colour: the feature layers a multi-layer
// image carries and the denoiser is guided by, computed by every integrator from its own camera
// ray (and by the AOV integrator, so that a layer equals the AOV render).

#include "kousen/accel/primitive.h"
#include "kousen/geometry/ray.h"
#include "kousen/math/rgb.h"
#include "kousen/math/vec.h"

namespace kousen {

// The diffuse colour, the unit shading normal and the distance from the eye. All zero for a miss.
struct Features {
  Rgb albedo{0.0f};
  Vec3 normal{0, 0, 0};
  float depth = 0;
};

// Of `hit`, the nearest hit of `ray`, whose surface is `si` (with uv where its material reads
// them).
Features featuresAt(const Hit& hit, const Ray& ray, const SurfaceInteraction& si);

}  // namespace kousen
