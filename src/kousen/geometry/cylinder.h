#pragma once
// pbrt's (and Mitsuba's) open cylinder, in its own object space (a Placed<...> of
// geometry/placement.h puts it in the scene), solved in double precision (geometry/placement.h says
// why). Texture coordinates: pbrt's, u = φ/φmax around the axis, v along it.

#include <cstdint>
#include <numbers>
#include <optional>

#include "kousen/geometry/placement.h"

namespace kousen {

// The open cylinder x² + y² = r², zMin ≤ z ≤ zMax, 0 ≤ φ ≤ φmax; the normal points away from
// the axis.
struct Cylinder {
  float radius, zMin, zMax;
  float phiMax = 2 * std::numbers::pi_v<float>;  // radians

  static constexpr uint32_t kParts = 1;
  std::optional<ShapeHit> intersect(const Ray& ray, float tMin) const;
  SurfaceInteraction surface(const Ray& ray, const ShapeHit& hit, bool uv) const;
  Bounds3 bounds() const { return {{-radius, -radius, zMin}, {radius, radius, zMax}}; }
  AreaSample sampleArea(uint32_t part, const Vec2& u) const;
  // Even only when the transform is a similarity across the axis and keeps the axis
  // perpendicular to it.
  float areaScale(uint32_t part, const Transform& toWorld) const;
};

}  // namespace kousen
