#pragma once
// pbrt's cylinder and disk and Mitsuba's cube, each in its own object space (a Placed<...> puts
// it in the scene). Intersections are solved in double precision, so that a ray leaving the
// surface (its origin pushed off it, geometry/spawn.h) finds its start behind it, up to the
// rounding of the transform to object space, which tMin covers.
// Texture coordinates are pbrt's: u = φ/φmax around the axis; v along a cylinder's axis, or
// from a disk's rim inwards; on a box face, the face's two other axes from its low corner.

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

// The solid box between two corners; normals point out. Each face is a part (hit.index: 2·axis,
// +1 for the high side) for light sampling.
struct Box {
  Bounds3 box;

  static constexpr uint32_t kParts = 6;
  std::optional<ShapeHit> intersect(const Ray& ray, float tMin) const;
  SurfaceInteraction surface(const Ray& ray, const ShapeHit& hit, bool uv) const;
  Bounds3 bounds() const { return box; }
  AreaSample sampleArea(uint32_t face, const Vec2& u) const;
  float areaScale(uint32_t face, const Transform& toWorld) const;
};

}  // namespace kousen
