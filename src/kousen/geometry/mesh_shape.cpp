#include "kousen/geometry/mesh_shape.h"

namespace kousen {

MeshShape::MeshShape(std::shared_ptr<const TriangleMesh> mesh) : mesh_(std::move(mesh)) {
  std::vector<Bounds3> boxes;
  std::vector<uint32_t> triangles;
  for (uint32_t t = 0; t < mesh_->triangleCount(); ++t) {
    if (mesh_->isDegenerate(t)) {
      ++degenerate_;
      continue;
    }
    Bounds3 b;
    for (int k = 0; k < 3; ++k) b.extend(mesh_->positions[mesh_->indices[3 * t + k]]);
    boxes.push_back(b);
    triangles.push_back(t);
    bounds_ = {min(bounds_.lo, b.lo), max(bounds_.hi, b.hi)};
  }
  tree_ = BvhTree(boxes);
  packed_.reserve(triangles.size());
  for (uint32_t slot : tree_.order()) {
    const uint32_t t = triangles[slot];
    const Vec3& p0 = mesh_->positions[mesh_->indices[3 * t]];
    packed_.push_back({p0, mesh_->positions[mesh_->indices[3 * t + 1]] - p0,
                       mesh_->positions[mesh_->indices[3 * t + 2]] - p0, t});
  }
}

std::optional<ShapeHit> MeshShape::intersect(const Ray& ray) const {
  Ray r = ray;
  std::optional<ShapeHit> best;
  tree_.traverse(r, r.tMax, [&](uint32_t slot) {
    const Packed& tri = packed_[slot];
    if (auto h = intersectTriangleEdges(r, tri.p0, tri.v1, tri.v2)) {
      r.tMax = h->t;
      best = h;
      best->index = tri.index;
    }
    return false;
  });
  return best;
}

bool MeshShape::occluded(const Ray& ray) const {
  bool hit = false;
  tree_.traverse(ray, ray.tMax, [&](uint32_t slot) {
    const Packed& tri = packed_[slot];
    return hit = bool(intersectTriangleEdges(ray, tri.p0, tri.v1, tri.v2));
  });
  return hit;
}

size_t MeshShape::memoryBytes() const {
  return packed_.size() * sizeof(Packed) + tree_.nodes().size() * sizeof(BvhTree::Node) +
         tree_.order().size() * sizeof(uint32_t);
}

}  // namespace kousen
