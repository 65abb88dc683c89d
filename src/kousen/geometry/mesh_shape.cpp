#include "kousen/geometry/mesh_shape.h"

#include "kousen/util/parallel.h"

namespace kousen {

MeshShape::MeshShape(std::shared_ptr<const TriangleMesh> mesh) : mesh_(std::move(mesh)) {
  // Which triangles have area is decided side by side; the list keeps the mesh's order.
  const size_t count = mesh_->triangleCount();
  std::vector<uint8_t> hasArea(count);
  parallelFor(count, 16384, 0, [&](size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) hasArea[t] = !mesh_->isDegenerate(t);
  });
  std::vector<uint32_t> triangles;
  triangles.reserve(count);
  for (uint32_t t = 0; t < count; ++t) {
    if (hasArea[t])
      triangles.push_back(t);
    else
      ++degenerate_;
  }
  tree_ = Bvh8(*mesh_, triangles);
  bounds_ = tree_.bounds();
}

}  // namespace kousen
