#pragma once

#include "kousen/geometry/shape.h"

namespace kousen {

// The infinite plane through `point` with unit `normal`.
class Plane final : public Shape {
 public:
  Plane(const Vec3& point, const Vec3& normal);

  std::optional<ShapeHit> intersect(const Ray& ray) const override;
  SurfaceInteraction surface(const Ray& ray, const ShapeHit& hit, bool uv) const override;
  Bounds3 bounds() const override { return Bounds3::infinite(); }

 private:
  Vec3 point_, normal_, tangent_, bitangent_;
};

}  // namespace kousen
