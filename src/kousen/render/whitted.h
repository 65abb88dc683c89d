#pragma once

#include "kousen/light/emitters.h"
#include "kousen/math/rgb.h"
#include "kousen/render/integrator.h"
#include "kousen/scene/scene.h"

namespace kousen {

struct SurfaceInteraction;

// Whitted-style recursive ray tracing as in the lecture: Phong local shading with shadow rays,
// then mirror reflection, see-through transparency and refraction, each a branch of the ray
// tree. A branch is cut at max depth or when its weight (the product of the coefficients on
// the way to it) drops below the scene's min_weight. Formulas: docs/scene-format.md.
// Emissive surfaces are area lights: each shading point sends its shadow ray to one point of
// one of them, drawn anew for every sample, so that soft shadows appear as the samples per
// pixel add up (Cook's distributed ray tracing). Without them it draws nothing at random.
class WhittedIntegrator final : public Integrator {
 public:
  explicit WhittedIntegrator(const Scene& scene) : scene_(scene), emitters_(*scene.aggregate) {}
  Rgb li(const Ray& cameraRay, Sampler& sampler, RayCounts& counts,
         Features* features) const override;

  // What fraction of a light's intensity reaches `si` along `shadowRay` (1 unblocked, 0 by an
  // opaque occluder, filtered by see-through and refracting occluders in between).
  Rgb transmittance(Ray shadowRay, const Vec3* lightPosition, RayCounts& counts) const;

 private:
  struct Tree {
    int budget;
    bool truncated = false;
    Features* features = nullptr;  // what the camera ray's hit looks like, when asked
  };
  Rgb trace(const Ray& ray, int depth, const Rgb& weight, Tree& tree, Sampler& sampler,
            RayCounts& counts) const;
  Rgb localShading(const SurfaceInteraction& si, const Material& m, const Vec3& n,
                   const Vec3& toEye, Sampler& sampler, RayCounts& counts) const;

  const Scene& scene_;
  Emitters emitters_;
};

}  // namespace kousen
