#pragma once

#include <memory>

#include "kousen/geometry/triangle.h"

namespace kousen {

// A closed UV sphere of about `triangles` triangles (poles fanned, every edge shared by exactly
// two triangles), optionally with a bumpy surface: generated test and benchmark meshes.
std::shared_ptr<TriangleMesh> makeSphereMesh(const Vec3& center, double radius, size_t triangles,
                                             bool bumpy = false);

}  // namespace kousen
