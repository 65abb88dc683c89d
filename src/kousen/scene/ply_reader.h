#pragma once

#include <filesystem>

#include "kousen/scene/mesh_file.h"

namespace kousen {

// A PLY file (ascii, binary little- or big-endian): the `vertex` element's x, y, z and, when
// present, nx, ny, nz and u, v (or s, t, texture_u, texture_v); `face` lists (vertex_indices or
// vertex_index) fanned into triangles; `tristrips` decoded as in ../shared/formats/rays.md
// (alternating winding, −1 restarts a strip, triangles repeating an index dropped). Other
// elements and properties are skipped. Counts are checked against the file's size before
// anything is allocated.
MeshFile readPly(const std::filesystem::path& path);

}  // namespace kousen
