#pragma once
// A valid scene description (validate() passed) made into a Scene: materials, textures and
// environment images read, meshes read within the memory budget, shapes and the acceleration
// structure built. Files that cannot be read fail with the Origin of the key that names them.

#include <filesystem>
#include <string>
#include <vector>

#include "kousen/scene/description.h"
#include "kousen/scene/limits.h"
#include "kousen/scene/scene.h"

namespace kousen {

// Relative file names resolve against `baseDir`. Non-fatal remarks (skipped degenerate
// triangles) go to `warnings`.
Scene buildScene(const SceneDescription& description, const std::filesystem::path& baseDir,
                 std::vector<std::string>* warnings, const Limits& limits);

}  // namespace kousen
