#pragma once
// A four-wide BVH over one mesh's triangles, for the bottom level of the hierarchy: each node
// holds its four children's boxes side by side, and each leaf its triangles in groups of four,
// so that one ray is tested against four boxes, or four triangles, in one go (SIMD through
// GCC's vector extensions: SSE/AVX where the machine has them, plain code elsewhere). Built by
// collapsing the binned-SAH binary BvhTree. The triangle test is the lecture's Möller–Trumbore,
// lane by lane the same operations as intersectTriangleEdges, so it gives the same bits.

#include <cstdint>
#include <optional>
#include <vector>

#include "kousen/accel/bvh_tree.h"
#include "kousen/geometry/triangle.h"

namespace kousen {

class Bvh4 {
 public:
  Bvh4() = default;
  // `triangles` are the mesh's triangle indices to include (degenerate ones left out).
  Bvh4(const TriangleMesh& mesh, const std::vector<uint32_t>& triangles);

  std::optional<ShapeHit> intersect(const Ray& ray) const;
  bool occluded(const Ray& ray) const;

  size_t memoryBytes() const;

  typedef float V4 __attribute__((vector_size(16)));
  typedef int32_t M4 __attribute__((vector_size(16)));

  struct alignas(16) Node {
    V4 lo[3], hi[3];  // the children's boxes, axis by axis
    // Inner child: its node index. Leaf child: ~first packet (negative); count in packets.
    int32_t child[4];
    uint8_t packets[4];  // 0 for inner children
    uint8_t children;    // slots in use, from the first (the others' boxes are empty)
  };

  struct alignas(16) Packet {
    V4 p0[3], v1[3], v2[3];  // P0 and the edges, lane by lane; unused lanes are all zero
    uint32_t index[4];
  };

 private:
  void collapse(const BvhTree& tree, const std::vector<uint32_t>& triangles,
                const TriangleMesh& mesh, uint32_t binaryNode, uint32_t into);

  std::vector<Node> nodes_;
  std::vector<Packet> packets_;
};

}  // namespace kousen
