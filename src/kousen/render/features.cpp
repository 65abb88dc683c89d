#include "kousen/render/features.h"

#include "kousen/material/material.h"

namespace kousen {

Features featuresAt(const Hit& hit, const Ray& ray, const SurfaceInteraction& si) {
  return {hit.material()->diffuseAt(si.uv), si.ns, hit.shapeHit.t * length(ray.d)};
}

}  // namespace kousen
