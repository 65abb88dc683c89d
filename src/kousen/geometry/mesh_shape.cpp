#include "kousen/geometry/mesh_shape.h"

namespace kousen {

MeshShape::MeshShape(std::shared_ptr<const TriangleMesh> mesh) : mesh_(std::move(mesh)) {
  std::vector<uint32_t> triangles;
  triangles.reserve(mesh_->triangleCount());
  for (uint32_t t = 0; t < mesh_->triangleCount(); ++t) {
    if (mesh_->isDegenerate(t)) {
      ++degenerate_;
      continue;
    }
    triangles.push_back(t);
    for (int k = 0; k < 3; ++k) bounds_.extend(mesh_->positions[mesh_->indices[3 * t + k]]);
  }
  tree_ = Bvh8(*mesh_, triangles);
}

}  // namespace kousen
