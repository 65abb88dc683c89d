#include "kousen/geometry/instance.h"

namespace kousen {

Instance::Instance(const Shape& shape, const Transform& toWorld)
    : shape_(shape), toWorld_(toWorld), toLocal_(toWorld.inverse()) {
  // The box around the transformed corners of the shape's box holds the transformed shape,
  // once widened by the rounding of the transform (a hit must not fall just outside it).
  const Bounds3 b = shape.bounds();
  for (int corner = 0; corner < 8; ++corner) {
    Vec3 error;
    const Vec3 p = toWorld.point(
        {corner & 1 ? b.hi.x : b.lo.x, corner & 2 ? b.hi.y : b.lo.y, corner & 4 ? b.hi.z : b.lo.z},
        Vec3{0.0f}, &error);
    bounds_.extend(p - error * 2);
    bounds_.extend(p + error * 2);
  }
}

SurfaceInteraction Instance::surface(const Ray& ray, const ShapeHit& hit) const {
  SurfaceInteraction local = shape_.surface(toLocal(ray), hit);
  SurfaceInteraction si = local;
  si.p = toWorld_.point(local.p, local.pError, &si.pError);
  si.ns = normalize(toWorld_.normal(local.ns));
  // A non-uniform scale can turn the two normals apart: keep ns in ng's hemisphere.
  si.ng = faceForward(normalize(toWorld_.normal(local.ng)), si.ns);
  return si;
}

}  // namespace kousen
