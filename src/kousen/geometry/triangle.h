#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "kousen/geometry/shape.h"
#include "kousen/math/float_bits.h"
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
// by Cramer's rule with scalar triple products, given P0 and the edges V1 = P1 − P0,
// V2 = P2 − P0. Edges count as inside (u, v ≥ 0, u + v ≤ 1) so a ray through an edge shared by
// two triangles cannot slip between them.
inline std::optional<ShapeHit> intersectTriangleEdges(const Ray& ray, const Vec3& p0,
                                                      const Vec3& v1, const Vec3& v2) {
  const Vec3 T = ray.o - p0;
  const Vec3 P = cross(ray.d, v2);
  const float det = dot(P, v1);  // = (V1×V2)·D up to sign: zero when the ray is parallel
  if (det == 0) return std::nullopt;
  const float invDet = 1 / det;
  const float u = dot(T, P) * invDet;
  if (!(u >= 0 && u <= 1)) return std::nullopt;
  const Vec3 Q = cross(T, v1);
  const float v = dot(ray.d, Q) * invDet;
  if (!(v >= 0 && u + v <= 1)) return std::nullopt;
  const float t = dot(v2, Q) * invDet;
  if (!(t > 0 && t < ray.tMax)) return std::nullopt;
  // A t within the rounding error of the triple product V2·(T×V1) is the ray's own surface.
  const Vec3 aT = abs(T), a1 = abs(v1);
  const Vec3 crossAbs{aT.y * a1.z + aT.z * a1.y, aT.z * a1.x + aT.x * a1.z,
                      aT.x * a1.y + aT.y * a1.x};
  if (t <= gamma(7) * dot(abs(v2), crossAbs) * std::abs(invDet)) return std::nullopt;
  return ShapeHit{t, u, v};
}

inline std::optional<ShapeHit> intersectTriangle(const Ray& ray, const Vec3& p0, const Vec3& p1,
                                                 const Vec3& p2) {
  return intersectTriangleEdges(ray, p0, p1 - p0, p2 - p0);
}

// Point, error bound, normals and uv of a hit on triangle `index` of `mesh`.
SurfaceInteraction triangleSurface(const TriangleMesh& mesh, uint32_t index, const ShapeHit& hit);

inline std::array<Vec3, 3> triangleVertices(const TriangleMesh& mesh, uint32_t index) {
  const uint32_t* idx = &mesh.indices[3 * size_t(index)];
  return {mesh.positions[idx[0]], mesh.positions[idx[1]], mesh.positions[idx[2]]};
}

// A point of the triangle uniformly by area (the square-root warp of u), normal V1 × V2.
AreaSample sampleTriangle(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec2& u);
// The same for triangle `index` of a mesh.
AreaSample sampleTriangle(const TriangleMesh& mesh, uint32_t index, const Vec2& u);

// One triangle of a mesh as a shape of its own (the brute-force reference; meshes are rendered
// through MeshShape).
class Triangle final : public Shape {
 public:
  Triangle(std::shared_ptr<const TriangleMesh> mesh, uint32_t index)
      : mesh_(std::move(mesh)), index_(index) {}

  std::optional<ShapeHit> intersect(const Ray& ray) const override;
  SurfaceInteraction surface(const Ray&, const ShapeHit& hit, bool) const override {
    return triangleSurface(*mesh_, index_, hit);
  }
  Bounds3 bounds() const override;
  uint32_t sampledParts() const override { return 1; }
  AreaSample sampleArea(uint32_t, const Vec2& u) const override {
    return sampleTriangle(*mesh_, index_, u);
  }
  std::optional<std::array<Vec3, 3>> triangle(uint32_t) const override {
    return triangleVertices(*mesh_, index_);
  }

 private:
  const Vec3& vertex(int k) const { return mesh_->positions[mesh_->indices[3 * index_ + k]]; }

  std::shared_ptr<const TriangleMesh> mesh_;
  uint32_t index_;
};

}  // namespace kousen
