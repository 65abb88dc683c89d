#pragma once

#include <memory>
#include <vector>

#include "kousen/accel/bvh_tree.h"
#include "kousen/geometry/triangle.h"

namespace kousen {

// A whole triangle mesh as one shape, with a bottom-level BVH over its triangles: the scene's
// hierarchy holds the mesh once, and a ray entering its box continues in this tree with
// plain (non-virtual) Möller–Trumbore tests on a packed copy of the triangles.
// ShapeHit::index is the triangle's index in the mesh.
class MeshShape final : public Shape {
 public:
  explicit MeshShape(std::shared_ptr<const TriangleMesh> mesh);

  std::optional<ShapeHit> intersect(const Ray& ray) const override;
  bool occluded(const Ray& ray) const override;
  SurfaceInteraction surface(const Ray&, const ShapeHit& hit) const override {
    return triangleSurface(*mesh_, hit.index, hit);
  }
  Bounds3 bounds() const override { return bounds_; }

  const TriangleMesh& mesh() const { return *mesh_; }
  const BvhTree& tree() const { return tree_; }
  // Triangles left out of the tree because they have no area (they can never be hit).
  size_t degenerateCount() const { return degenerate_; }
  size_t memoryBytes() const;

 private:
  struct Packed {
    Vec3 p0, v1, v2;  // P0 and the edges, exactly as intersectTriangle computes them
    uint32_t index;
  };
  std::shared_ptr<const TriangleMesh> mesh_;
  std::vector<Packed> packed_;  // in the tree's leaf order
  BvhTree tree_;
  Bounds3 bounds_;
  size_t degenerate_ = 0;
};

}  // namespace kousen
