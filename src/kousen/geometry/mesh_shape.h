#pragma once

#include <memory>
#include <vector>

#include "kousen/accel/bvh8.h"
#include "kousen/geometry/triangle.h"

namespace kousen {

// A whole triangle mesh as one shape, with a bottom-level eight-wide BVH over its triangles:
// the scene's hierarchy holds the mesh once, and a ray entering its box continues in this tree
// (accel/bvh8.h). ShapeHit::index is the triangle's index in the mesh.
class MeshShape final : public Shape {
 public:
  explicit MeshShape(std::shared_ptr<const TriangleMesh> mesh);

  std::optional<ShapeHit> intersect(const Ray& ray) const override { return tree_.intersect(ray); }
  bool occluded(const Ray& ray) const override { return tree_.occluded(ray); }
  SurfaceInteraction surface(const Ray&, const ShapeHit& hit, bool) const override {
    return triangleSurface(*mesh_, hit.index, hit);
  }
  Bounds3 bounds() const override { return bounds_; }
  uint32_t sampledParts() const override { return uint32_t(mesh_->triangleCount()); }
  AreaSample sampleArea(uint32_t part, const Vec2& u) const override {
    return sampleTriangle(*mesh_, part, u);
  }
  std::optional<std::array<Vec3, 3>> triangle(uint32_t part) const override {
    return triangleVertices(*mesh_, part);
  }

  const TriangleMesh& mesh() const { return *mesh_; }
  // Triangles left out of the tree because they have no area (they can never be hit).
  size_t degenerateCount() const { return degenerate_; }
  size_t memoryBytes() const { return tree_.memoryBytes(); }
  double sahCost() const { return tree_.sahCost(); }

 private:
  std::shared_ptr<const TriangleMesh> mesh_;
  Bvh8 tree_;
  Bounds3 bounds_;
  size_t degenerate_ = 0;
};

}  // namespace kousen
