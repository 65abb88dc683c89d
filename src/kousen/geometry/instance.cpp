#include "kousen/geometry/instance.h"

#include <algorithm>

namespace kousen {

Instance::Instance(const Shape& shape, const Transform& toWorld)
    : shape_(shape), toWorld_(toWorld), toLocal_(toWorld.inverse()) {
  extendBounds(toWorld, 0);
}

Instance::Instance(const Shape& shape, const AnimatedTransform& toWorld)
    : shape_(shape), toWorld_(toWorld.at(0)), toLocal_(toWorld_.inverse()), motion_(toWorld) {
  // The boxes at kSteps + 1 times, each padded by how far any point can move in half a step:
  // every position during the shutter is within that of the position at the nearest step.
  constexpr int kSteps = 64;
  const Bounds3 b = shape.bounds();
  double radius = 0;
  for (int corner = 0; corner < 8; ++corner)
    radius = std::max(radius,
                      double(length(Vec3{corner & 1 ? b.hi.x : b.lo.x, corner & 2 ? b.hi.y : b.lo.y,
                                         corner & 4 ? b.hi.z : b.lo.z})));
  const float pad = float(toWorld.maxSpeed(radius) * 0.5 / kSteps) * (1 + 1e-4f);
  for (int k = 0; k <= kSteps; ++k) extendBounds(toWorld.at(float(k) / kSteps), pad);
}

void Instance::extendBounds(const Transform& toWorld, float pad) {
  const Bounds3 b = boundsUnder(toWorld, shape_.bounds(), pad);
  bounds_.extend(b.lo);
  bounds_.extend(b.hi);
}

SurfaceInteraction Instance::surface(const Ray& ray, const ShapeHit& hit, bool uv) const {
  return surfaceUnder(toWorldAt(ray.time), shape_.surface(toLocal(ray), hit, uv));
}

}  // namespace kousen
