#pragma once

#include "kousen/geometry/shape.h"

namespace kousen {

class Sphere final : public Shape {
 public:
  Sphere(const Vec3& center, float radius) : center_(center), radius_(radius) {}

  std::optional<ShapeHit> intersect(const Ray& ray) const override;
  SurfaceInteraction surface(const Ray& ray, const ShapeHit& hit) const override;
  Bounds3 bounds() const override;
  uint32_t sampledParts() const override { return 1; }
  AreaSample sampleArea(uint32_t part, const Vec2& u) const override;

  const Vec3& center() const { return center_; }
  float radius() const { return radius_; }

 private:
  Vec3 center_;
  float radius_;
};

}  // namespace kousen
