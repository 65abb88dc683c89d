#pragma once

#include "kousen/light/emitters.h"
#include "kousen/material/bsdf.h"
#include "kousen/math/frame.h"
#include "kousen/math/rgb.h"
#include "kousen/render/integrator.h"
#include "kousen/scene/scene.h"

namespace kousen {

// Unidirectional path tracing of the rendering equation. At every vertex whose BSDF is not
// purely specular the direct light is estimated twice and the two combined by multiple
// importance sampling (Veach's power heuristic): a point on an emitter chosen by power, and the
// direction the BSDF samples (whose hit on an emitter is the second estimate). Point and
// directional lights, which no direction can hit, are sampled at every such vertex. Paths end by
// Russian roulette after three bounces, or at max_depth.
//
// Scattering is the material's Bsdf (material/bsdf.h): Lambertian, mirror or conductor, smooth
// or rough (GGX) dielectric, pass-through, and the coat. `emission` is radiance from the sides
// it names. Escaping paths see the environment map (light-sampled too, by MIS) or the constant
// background; `ambient` and the Phong highlight are Whitted-only and ignored here.
class PathIntegrator final : public Integrator {
 public:
  // How direct light from emitters is estimated; all three converge to the same image.
  enum class Strategy { kMis, kLightOnly, kBsdfOnly };

  explicit PathIntegrator(const Scene& scene, Strategy strategy = Strategy::kMis);
  Rgb li(const Ray& cameraRay, Sampler& sampler, RayCounts& counts,
         Features* features) const override;

  // The emitters light sampling chooses from (a mesh's emissive triangles each one).
  size_t emitterCount() const { return emitters_.size(); }

 private:
  // Direct light scattered by `bsdf` at si towards the path (ng faces the path's side).
  Rgb directLight(const SurfaceInteraction& si, const Frame& frame, const Vec3& ng,
                  const Bsdf& bsdf, Sampler& sampler, RayCounts& counts) const;

  // How often light sampling picks the environment rather than an emitter.
  float environmentChoice() const {
    return scene_.environment ? (emitters_.empty() ? 1.0f : 0.5f) : 0.0f;
  }

  const Scene& scene_;
  Strategy strategy_;
  Emitters emitters_;
};

}  // namespace kousen
