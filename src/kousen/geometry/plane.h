#pragma once

#include <cmath>

#include "kousen/geometry/shape.h"
#include "kousen/math/float_bits.h"

namespace kousen {

// The infinite plane through `point` with unit `normal`.
class Plane final : public Shape {
 public:
  Plane(const Vec3& point, const Vec3& normal);

  // Inline: the scene's aggregate tests its planes by this directly, ray after ray.
  std::optional<ShapeHit> intersect(const Ray& ray) const override {
    const float denom = dot(ray.d, normal_);
    if (denom == 0) return std::nullopt;
    const Vec3 toPlane = point_ - ray.o;
    const float num = dot(toPlane, normal_);
    const float t = num / denom;
    if (!(t > 0 && t < ray.tMax)) return std::nullopt;
    // The signed distance `num` is only known to within the rounding of point − o.
    if (std::abs(num) <= gamma(4) * dot(abs(normal_), abs(point_) + abs(ray.o)))
      return std::nullopt;
    return ShapeHit{t};
  }
  SurfaceInteraction surface(const Ray& ray, const ShapeHit& hit, bool uv) const override;
  Bounds3 bounds() const override { return Bounds3::infinite(); }

 private:
  Vec3 point_, normal_, tangent_, bitangent_;
};

}  // namespace kousen
