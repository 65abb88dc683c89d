#include "kousen/geometry/plane.h"

#include <cmath>

#include "kousen/math/float_bits.h"

namespace kousen {

Plane::Plane(const Vec3& point, const Vec3& normal) : point_(point), normal_(normalize(normal)) {
  const Vec3 helper = std::abs(normal_.x) > 0.9f ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
  tangent_ = normalize(cross(helper, normal_));
  bitangent_ = cross(normal_, tangent_);
}

SurfaceInteraction Plane::surface(const Ray& ray, const ShapeHit& hit, bool) const {
  Vec3 p = ray.at(hit.t);
  p -= normal_ * dot(p - point_, normal_);  // project onto the plane
  SurfaceInteraction si;
  si.p = p;
  si.pError = gamma(6) * (abs(p) + abs(point_));
  si.ng = si.ns = normal_;
  const Vec3 local = p - point_;
  si.uv = {dot(local, tangent_), dot(local, bitangent_)};
  return si;
}

}  // namespace kousen
