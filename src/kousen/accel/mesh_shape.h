#pragma once

#include <memory>
#include <vector>

#include "kousen/accel/bvh8.h"
#include "kousen/geometry/triangle.h"

namespace kousen {

// A whole triangle mesh as one shape. ShapeHit::index is the triangle's index in the mesh.
// A mesh that rays are traced against on its own (an instance's, `kousen trace`'s) has a
// bottom-level eight-wide BVH over its triangles (accel/bvh8.h); a mesh placed directly in a
// scene has none, as the scene's tree takes its triangles in (accel/bvh.h), and its
// intersect() and occluded() then find nothing.
class MeshShape final : public Shape {
 public:
  enum class Tree { kOwn, kInScene };
  explicit MeshShape(std::shared_ptr<const TriangleMesh> mesh, Tree tree = Tree::kOwn);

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
  // The triangles with area, in the mesh's order: those a tree holds (the others can never be
  // hit).
  std::vector<uint32_t> trianglesWithArea() const;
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
