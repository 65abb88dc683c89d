#pragma once

#include "kousen/geometry/shape.h"

namespace kousen {

// The lecture's sphere; optionally moving, from `center` at shutter open (ray time 0) to
// `centerEnd` at shutter close (time 1), in a straight line: motion blur.
class Sphere final : public Shape {
 public:
  Sphere(const Vec3& center, float radius) : Sphere(center, radius, center) {}
  Sphere(const Vec3& center, float radius, const Vec3& centerEnd)
      : center_(center), motion_(centerEnd - center), radius_(radius) {}

  std::optional<ShapeHit> intersect(const Ray& ray) const override;
  SurfaceInteraction surface(const Ray& ray, const ShapeHit& hit, bool uv) const override;
  Bounds3 bounds() const override;
  // A moving sphere is not sampled as a light (it still glows where rays hit it).
  uint32_t sampledParts() const override { return moves() ? 0 : 1; }
  AreaSample sampleArea(uint32_t part, const Vec2& u) const override;
  std::optional<Spherical> spherical(uint32_t) const override {
    return moves() ? std::nullopt : std::optional<Spherical>(Spherical{center_, radius_});
  }

  const Vec3& center() const { return center_; }
  bool moves() const { return motion_ != Vec3{0.0f}; }
  Vec3 centerAt(float time) const { return moves() ? center_ + motion_ * time : center_; }
  float radius() const { return radius_; }

 private:
  Vec3 center_, motion_;
  float radius_;
};

}  // namespace kousen
