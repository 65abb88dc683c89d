#pragma once
// An eight-wide BVH: each node holds its eight children's boxes side by side, so one ray is
// tested against eight boxes in one go (AVX where the machine has it, GCC's vector extensions
// elsewhere). Its leaves hold triangles in packets of four, spheres in packets of four, or
// other shapes one by one, each leaf one kind. A mesh's own tree holds only its triangles
// (MeshShape); a scene's top level holds the triangles of its meshes, its spheres and its other
// shapes together, so that a ray meets them all in one traversal (BvhAggregate). Built by
// collapsing the binned-SAH binary BvhTree.
//
// The triangle test is watertight (Woop, Benthin & Wald 2013): the ray is sheared into its own
// frame and the edge functions are computed from the same rounded vertex coordinates in every
// triangle that shares the edge, so a ray cannot slip between two triangles. The lecture's
// Möller–Trumbore (intersectTriangleEdges) is the reference it is tested against. The sphere
// test is Sphere::intersect's arithmetic, operation for operation, four spheres at a time.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "kousen/geometry/bvh_tree.h"
#include "kousen/geometry/shape.h"
#include "kousen/geometry/triangle.h"
#include "kousen/math/lanes4.h"

namespace kousen {

class Bvh8 {
 public:
  enum class Kind : uint8_t { kTriangle, kSphere, kShape };

  // What a tree holds. Each hit reports its kind and an id: a triangle's is its mesh's
  // firstId + its index in the mesh, a sphere's or a shape's its place in its list.
  struct Contents {
    struct Mesh {
      const TriangleMesh* mesh;
      std::vector<uint32_t> triangles;  // which of its triangles (degenerate ones left out)
      uint32_t firstId = 0;
    };
    struct Sphere {
      Vec3 center;
      float radius;
    };
    std::vector<Mesh> meshes = {};
    std::vector<Sphere> spheres = {};
    std::vector<const Shape*> shapes = {};  // bounded, tested through their own intersect()
  };

  Bvh8() = default;
  explicit Bvh8(const Contents& contents);
  // A mesh's own tree: ShapeHit::index is the triangle's index in the mesh.
  Bvh8(const TriangleMesh& mesh, std::vector<uint32_t> triangles)
      : Bvh8(Contents{.meshes = {{&mesh, std::move(triangles)}}}) {}

  // For trees of triangles only (onlyTriangles()): the closest hit, its index the triangle's id.
  std::optional<ShapeHit> intersect(const Ray& ray) const;
  bool occluded(const Ray& ray) const;

  // For any tree. A shape's hit is the one it reports, with its own index.
  struct ItemHit {
    ShapeHit hit;
    Kind kind;
    uint32_t id;
  };
  std::optional<ItemHit> intersectItems(const Ray& ray) const;
  bool occludedItems(const Ray& ray) const;

  bool onlyTriangles() const { return spheres_.empty() && shapes_.empty(); }
  size_t memoryBytes() const;
  // The expected cost of a ray through the root box, in box tests of a node plus tests of a
  // packet: each weighted by the probability (surface area) of entering it. The measure
  // Embree's statistics print, so the two trees can be compared.
  double sahCost() const { return sahCost_; }
  // The box of everything in the tree (empty for nothing).
  const Bounds3& bounds() const { return bounds_; }

  typedef float V8 __attribute__((vector_size(32)));
  typedef int32_t M8 __attribute__((vector_size(32)));
  using V4 = Float4;
  using M4 = Int4;

  // A child reference: an inner node's byte offset in the node array over 8 (≥ 0), or a leaf
  // as ~(first packet · 64 + kind · 16 + packets), its packets in the array of its kind.
  struct alignas(32) Node {
    V8 bounds[6];  // lo x, y, z, then hi x, y, z of the children; unused slots are empty boxes
    int32_t child[8];
  };
  static constexpr uint32_t kNodeScale = sizeof(Node) / 8;  // an inner reference's unit

  struct alignas(16) Packet {
    V4 p[3][3];  // p[k][axis]: vertex k of the four triangles; unused lanes are NaN
    uint32_t index[4];
  };

  struct alignas(16) SpherePacket {
    V4 center[3];  // unused lanes are NaN
    V4 radius;
    V4 centerMax;  // the largest |coordinate| of each centre, for the error bound
    uint32_t index[4];
  };

  struct ShapeEntry {
    const Shape* shape;
    uint32_t index;
  };

 private:
  struct Leaf {
    uint32_t begin, count;  // the leaf's slots in the binary tree's order()
    Kind kind;
    uint32_t first;  // where its packets go in the array of its kind
  };
  // Lays out the eight-wide node `into` over the binary subtree at binaryNode (and, recursively,
  // its inner children), listing the leaves and counting their packets of each kind.
  void collapse(const BvhTree& tree, std::span<const uint8_t> kinds, uint32_t binaryNode,
                uint32_t into, std::vector<Leaf>& leaves, size_t (&packets)[3]);

  friend struct Bvh8Access;  // the tests' view of the arrays (tests/test_bvh.cpp)

  BvhTree::Array<Node> nodes_;
  BvhTree::Array<Packet> packets_;
  std::vector<SpherePacket> spheres_;
  std::vector<ShapeEntry> shapes_;
  Bounds3 bounds_;
  double sahCost_ = 0;
};

}  // namespace kousen
