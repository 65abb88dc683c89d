#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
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
  std::vector<std::filesystem::path> files;  // every file read: the mesh's, its MTL, its buffers
};

// By extension: .obj (with its MTL), .ply (ascii or binary), .gltf/.glb; a folder: every .obj,
// .ply, .gltf and .glb in it, in file-name order, as one mesh. Throws InputError naming the file
// and the place on anything missing, unreadable or malformed. `maxBytes` bounds what a file may
// make of itself beyond its size (glTF nodes placing one mesh many times).
MeshFile readMeshFile(const std::filesystem::path& path,
                      uint64_t maxBytes = std::numeric_limits<uint64_t>::max());

}  // namespace kousen
