#include "kousen/render/scene_render.h"

#include "kousen/render/path.h"
#include "kousen/render/whitted.h"

namespace kousen {

std::unique_ptr<Integrator> integratorFor(const Scene& scene, std::optional<Aov> aov) {
  if (aov) return std::make_unique<AovIntegrator>(scene, *aov);
  if (scene.settings.integrator == IntegratorKind::kPath)
    return std::make_unique<PathIntegrator>(scene);
  return std::make_unique<WhittedIntegrator>(scene);
}

RenderJob jobFor(const Scene& scene) {
  const RenderSettings& s = scene.settings;
  return {.width = s.width,
          .height = s.height,
          .spp = s.spp,
          .seed = s.seed,
          .filter = s.filter,
          .motionBlur = scene.hasMotion};
}

}  // namespace kousen
