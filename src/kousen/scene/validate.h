#pragma once
// Every check a scene description must pass before it is built, whichever reader filled it:
// ranges, limits, the relations between values (exactly one of look_at and view, a conductor's
// eta with its k, …) and the names one part gives another (materials, meshes). The first
// failure throws InputError naming where the value was written.

#include "kousen/scene/description.h"
#include "kousen/scene/limits.h"

namespace kousen {

void validate(const SceneDescription& scene, const Limits& limits);

}  // namespace kousen
