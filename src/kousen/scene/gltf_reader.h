#pragma once

#include <cstdint>
#include <filesystem>

#include "kousen/scene/mesh_file.h"

namespace kousen {

// A glTF 2.0 file (.gltf with its buffers, or binary .glb) through tinygltf: the triangles of
// every mesh the default scene's node tree places, moved to the scene's space by the nodes'
// transforms, as one mesh. Base colours become diffuse materials (docs/scene-format.md says
// what is kept). Every accessor, buffer view and index is checked before it is read. Nodes may
// place a mesh many times: past `maxBytes` of placed geometry it refuses before copying.
MeshFile readGltf(const std::filesystem::path& path, uint64_t maxBytes);

}  // namespace kousen
