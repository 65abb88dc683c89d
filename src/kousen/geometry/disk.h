#pragma once
// pbrt's disk (and Mitsuba's), in its own object space (a Placed<...> of geometry/placement.h puts
// it in the scene), solved in double precision (geometry/placement.h says why). Texture
// coordinates: pbrt's, u = φ/φmax around the axis, v from the rim inwards.

#include <cstdint>
#include <numbers>
#include <optional>

#include "kousen/geometry/placement.h"

namespace kousen {

// The annulus sector innerRadius ≤ ρ ≤ radius, 0 ≤ φ ≤ φmax in the plane z = height; the normal
// is +z.
struct Disk {
  float height, radius, innerRadius = 0;
  float phiMax = 2 * std::numbers::pi_v<float>;

  static constexpr uint32_t kParts = 1;
  std::optional<ShapeHit> intersect(const Ray& ray, float tMin) const;
  SurfaceInteraction surface(const Ray& ray, const ShapeHit& hit, bool uv) const;
  Bounds3 bounds() const { return {{-radius, -radius, height}, {radius, radius, height}}; }
  AreaSample sampleArea(uint32_t part, const Vec2& u) const;
  float areaScale(uint32_t, const Transform& toWorld) const {
    return areaScaleUnder(toWorld, {0, 0, 1});
  }
};

}  // namespace kousen
