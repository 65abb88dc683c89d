#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "kousen/geometry/shape.h"
#include "kousen/math/transform.h"

namespace kousen {

// Shared vertex data of a triangle mesh, already in world space. `normals` and `uvs` are
// either empty or one per position.
struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<Vec2> uvs;
  std::vector<uint32_t> indices;  // three per triangle

  size_t triangleCount() const { return indices.size() / 3; }
  // Moves the mesh to world space (normals by the inverse transpose).
  void apply(const Transform& toWorld);
  // Zero area (or non-finite): such a triangle can never be hit and has no normal.
  bool isDegenerate(size_t triangle) const;
};

// Möller & Trumbore (1997), exactly as in the lecture: solve E + D·t = (1−u−v)·P0 + u·P1 + v·P2
// by Cramer's rule with scalar triple products. Edges count as inside (u, v ≥ 0, u + v ≤ 1) so a
// ray through an edge shared by two triangles cannot slip between them.
std::optional<ShapeHit> intersectTriangle(const Ray& ray, const Vec3& p0, const Vec3& p1,
                                          const Vec3& p2);

class Triangle final : public Shape {
 public:
  Triangle(std::shared_ptr<const TriangleMesh> mesh, uint32_t index)
      : mesh_(std::move(mesh)), index_(index) {}

  std::optional<ShapeHit> intersect(const Ray& ray) const override;
  SurfaceInteraction surface(const Ray& ray, const ShapeHit& hit) const override;
  Bounds3 bounds() const override;

 private:
  const Vec3& vertex(int k) const { return mesh_->positions[mesh_->indices[3 * index_ + k]]; }

  std::shared_ptr<const TriangleMesh> mesh_;
  uint32_t index_;
};

}  // namespace kousen
