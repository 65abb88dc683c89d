#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "kousen/geometry/triangle.h"
#include "kousen/material/material.h"

namespace kousen {

// A triangle mesh as read from a file. Triangles are in the file's face order after
// triangulation (the order ../shared/formats/rays.md numbers them in): a polygon
// (v0, v1, …, vk) becomes the fan (v0, vi, vi+1); vertices are shared where the file shares them.
struct MeshFile {
  std::shared_ptr<TriangleMesh> mesh;
  std::vector<Material> materials;    // from the file (OBJ's MTL), if any
  std::vector<int> triangleMaterial;  // index into `materials`, or -1 where the file names none
  std::vector<std::string> warnings;
};

// By extension: .obj (with its MTL), .ply (ascii or binary); a folder: every .obj and .ply in
// it, in file-name order, as one mesh. Throws InputError naming the file and the place on
// anything missing, unreadable or malformed.
MeshFile readMeshFile(const std::filesystem::path& path);

}  // namespace kousen
