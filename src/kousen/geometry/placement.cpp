#include "kousen/geometry/placement.h"

#include "kousen/math/frame.h"

namespace kousen {

Bounds3 boundsUnder(const Transform& toWorld, const Bounds3& box, float pad) {
  Bounds3 b;
  for (int corner = 0; corner < 8; ++corner) {
    Vec3 error;
    const Vec3 p =
        toWorld.point({corner & 1 ? box.hi.x : box.lo.x, corner & 2 ? box.hi.y : box.lo.y,
                       corner & 4 ? box.hi.z : box.lo.z},
                      Vec3{0.0f}, &error);
    b.extend(p - error * 2 - Vec3{pad});
    b.extend(p + error * 2 + Vec3{pad});
  }
  return b;
}

SurfaceInteraction surfaceUnder(const Transform& toWorld, const SurfaceInteraction& local) {
  SurfaceInteraction si = local;
  si.p = toWorld.point(local.p, local.pError, &si.pError);
  si.ns = normalize(toWorld.normal(local.ns));
  // A non-uniform scale can turn the two normals apart: keep ns in ng's hemisphere.
  si.ng = faceForward(normalize(toWorld.normal(local.ng)), si.ns);
  return si;
}

float areaScaleUnder(const Transform& toWorld, const Vec3& n) {
  const Frame f = Frame::fromZ(n);
  return length(cross(toWorld.vector(f.s), toWorld.vector(f.t)));
}

}  // namespace kousen
