#include "kousen/render/aov.h"

#include "kousen/material/material.h"

namespace kousen {

bool aovIsData(Aov aov) { return aov != Aov::kAlbedo && aov != Aov::kHitmask; }

Rgb AovIntegrator::li(const Ray& ray, Sampler&, RayCounts& counts) const {
  ++counts.camera;
  const auto hit = scene_.aggregate->intersect(ray);
  if (!hit) return Rgb{0.0f};
  switch (aov_) {
    case Aov::kHitmask:
      return {1, 0, 0};
    case Aov::kDepth:
      return Rgb{hit->shapeHit.t * length(ray.d)};
    case Aov::kAlbedo:
      return hit->material()->diffuseAt(hit->surface(ray, true).uv);
    case Aov::kNormal: {  // the components of the unit vector, −1 to 1, as they are
      const Vec3 n = hit->surface(ray, false).ns;
      return {n.x, n.y, n.z};
    }
    case Aov::kUv: {
      const Vec2 uv = hit->surface(ray, true).uv;
      return {uv.x, uv.y, 0};
    }
  }
  return Rgb{0.0f};
}

}  // namespace kousen
