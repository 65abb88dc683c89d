#pragma once
// A solid box (Mitsuba's cube), in its own object space (a Placed<...> of geometry/placement.h puts
// it in the scene), solved in double precision (geometry/placement.h says why). Texture
// coordinates: on a face, the face's two other axes from its low corner.

#include <cstdint>
#include <optional>

#include "kousen/geometry/placement.h"

namespace kousen {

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
