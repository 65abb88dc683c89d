#pragma once

#include "kousen/geometry/shape.h"
#include "kousen/math/transform.h"

namespace kousen {

// A shape placed again under a transform, without copying it: rays go to the shape's own space
// (its BVH is shared by every placement), hits come back to the scene's. The ray parameter t is
// the same in both spaces because the direction is transformed with the ray, not normalized.
// The placed shape must outlive the instance (the scene owns both).
class Instance final : public Shape {
 public:
  Instance(const Shape& shape, const Transform& toWorld);

  std::optional<ShapeHit> intersect(const Ray& ray) const override {
    return shape_.intersect(toLocal(ray));
  }
  bool occluded(const Ray& ray) const override { return shape_.occluded(toLocal(ray)); }
  SurfaceInteraction surface(const Ray& ray, const ShapeHit& hit) const override;
  Bounds3 bounds() const override { return bounds_; }

 private:
  Ray toLocal(const Ray& r) const {
    return {toLocal_.point(r.o), toLocal_.vector(r.d), r.tMax, r.time};
  }

  const Shape& shape_;
  Transform toWorld_, toLocal_;
  Bounds3 bounds_;
};

}  // namespace kousen
