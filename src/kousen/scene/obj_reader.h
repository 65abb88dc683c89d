#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "kousen/geometry/triangle.h"
#include "kousen/material/material.h"

namespace kousen {

// A Wavefront OBJ file (through tinyobjloader), polygons fanned into triangles, vertices shared
// where position, normal and uv indices all agree.
struct ObjMesh {
  std::shared_ptr<TriangleMesh> mesh;
  std::vector<Material> materials;    // from the MTL file, if any
  std::vector<int> triangleMaterial;  // index into `materials`, or -1 where the file names none
  std::vector<std::string> warnings;
};

// Throws InputError naming the file on a missing, unreadable or malformed file.
ObjMesh readObj(const std::filesystem::path& path);

}  // namespace kousen
