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
  // The box around the transformed corners of the shape's box holds the transformed shape,
  // once widened by the rounding of the transform (a hit must not fall just outside it).
  const Bounds3 b = shape_.bounds();
  for (int corner = 0; corner < 8; ++corner) {
    Vec3 error;
    const Vec3 p = toWorld.point(
        {corner & 1 ? b.hi.x : b.lo.x, corner & 2 ? b.hi.y : b.lo.y, corner & 4 ? b.hi.z : b.lo.z},
        Vec3{0.0f}, &error);
    bounds_.extend(p - error * 2 - Vec3{pad});
    bounds_.extend(p + error * 2 + Vec3{pad});
  }
}

SurfaceInteraction Instance::surface(const Ray& ray, const ShapeHit& hit, bool uv) const {
  SurfaceInteraction local = shape_.surface(toLocal(ray), hit, uv);
  SurfaceInteraction si = local;
  const Transform toWorld = toWorldAt(ray.time);
  si.p = toWorld.point(local.p, local.pError, &si.pError);
  si.ns = normalize(toWorld.normal(local.ns));
  // A non-uniform scale can turn the two normals apart: keep ns in ng's hemisphere.
  si.ng = faceForward(normalize(toWorld.normal(local.ng)), si.ns);
  return si;
}

}  // namespace kousen
