#pragma once
// What rendering a loaded scene takes, decided in one place for the CLI and the Python module:
// its integrator (or an AOV's) and the job its settings describe.

#include <memory>
#include <optional>

#include "kousen/render/aov.h"
#include "kousen/render/integrator.h"
#include "kousen/render/renderer.h"
#include "kousen/scene/scene.h"

namespace kousen {

// The AOV's integrator when one is asked for, else the scene's.
std::unique_ptr<Integrator> integratorFor(const Scene& scene, std::optional<Aov> aov);

// The scene's size, samples, seed, filter and motion as a job (threads and the rest default).
RenderJob jobFor(const Scene& scene);

}  // namespace kousen
