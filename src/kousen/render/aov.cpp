#include "kousen/render/aov.h"

namespace kousen {

bool aovIsData(Aov aov) { return aov != Aov::kAlbedo && aov != Aov::kHitmask; }

Rgb AovIntegrator::li(const Ray& ray, Sampler&, RayCounts& counts, Features* features) const {
  ++counts.camera;
  const auto hit = scene_.aggregate->intersect(ray);
  if (!hit) return Rgb{0.0f};
  const SurfaceInteraction si = hit->surface(ray, true);
  const Features f = featuresAt(*hit, ray, si);
  if (features) *features = f;
  switch (aov_) {
    case Aov::kHitmask:
      return {1, 0, 0};
    case Aov::kDepth:
      return Rgb{f.depth};
    case Aov::kAlbedo:
      return f.albedo;
    case Aov::kNormal:  // the components of the unit vector, −1 to 1, as they are
      return {f.normal.x, f.normal.y, f.normal.z};
    case Aov::kUv:
      return {si.uv.x, si.uv.y, 0};
  }
  return Rgb{0.0f};
}

}  // namespace kousen
