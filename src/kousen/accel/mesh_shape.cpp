#include "kousen/accel/mesh_shape.h"

#include "kousen/util/parallel.h"

namespace kousen {

MeshShape::MeshShape(std::shared_ptr<const TriangleMesh> mesh, Tree tree) : mesh_(std::move(mesh)) {
  std::vector<uint32_t> triangles = trianglesWithArea();
  degenerate_ = mesh_->triangleCount() - triangles.size();
  if (tree == Tree::kOwn) {
    tree_ = Bvh8(*mesh_, std::move(triangles));
    bounds_ = tree_.bounds();
    return;
  }
  for (uint32_t t : triangles)
    for (const Vec3& p : triangleVertices(*mesh_, t)) bounds_.extend(p);
}

std::vector<uint32_t> MeshShape::trianglesWithArea() const {
  // Which triangles have area is decided side by side; the list keeps the mesh's order.
  const size_t count = mesh_->triangleCount();
  std::vector<uint8_t> hasArea(count);
  parallelFor(count, 16384, 0, [&](size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) hasArea[t] = !mesh_->isDegenerate(t);
  });
  std::vector<uint32_t> triangles;
  triangles.reserve(count);
  for (uint32_t t = 0; t < count; ++t)
    if (hasArea[t]) triangles.push_back(t);
  return triangles;
}

}  // namespace kousen
