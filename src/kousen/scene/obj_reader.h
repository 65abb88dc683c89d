#pragma once

#include <filesystem>

#include "kousen/scene/mesh_file.h"

namespace kousen {

// A Wavefront OBJ file through tinyobjloader, with its MTL materials; vertices shared where
// position, normal and uv indices all agree.
MeshFile readObj(const std::filesystem::path& path);

}  // namespace kousen
