#pragma once

#include <optional>

#include "kousen/geometry/placement.h"
#include "kousen/geometry/shape.h"
#include "kousen/math/animated_transform.h"
#include "kousen/math/transform.h"

namespace kousen {

// A shape placed again under a transform, without copying it: rays go to the shape's own space
// (its BVH is shared by every placement), hits come back to the scene's. The ray parameter t is
// the same in both spaces because the direction is transformed with the ray, not normalized.
// The placed shape must outlive the instance (the scene owns both). A moving instance has a
// transform at shutter open and one at close: each ray sees the placement of its time, and the
// box in the BVH is the one swept over the shutter.
class Instance final : public Shape {
 public:
  Instance(const Shape& shape, const Transform& toWorld);
  Instance(const Shape& shape, const AnimatedTransform& toWorld);

  std::optional<ShapeHit> intersect(const Ray& ray) const override {
    return shape_.intersect(toLocal(ray));
  }
  bool occluded(const Ray& ray) const override { return shape_.occluded(toLocal(ray)); }
  SurfaceInteraction surface(const Ray& ray, const ShapeHit& hit, bool uv) const override;
  Bounds3 bounds() const override { return bounds_; }

 private:
  Transform toWorldAt(float time) const { return motion_ ? motion_->at(time) : toWorld_; }
  Ray toLocal(const Ray& r) const {
    return rayUnder(motion_ ? motion_->at(r.time).inverse() : toLocal_, r);
  }
  // Extends bounds_ by the shape's box under `toWorld`, widened by `pad`.
  void extendBounds(const Transform& toWorld, float pad);

  const Shape& shape_;
  Transform toWorld_, toLocal_;
  std::optional<AnimatedTransform> motion_;
  Bounds3 bounds_;
};

}  // namespace kousen
