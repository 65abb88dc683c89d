#pragma once
// An eight-wide BVH over one mesh's triangles, for the bottom level of the hierarchy: each node
// holds its eight children's boxes side by side, so one ray is tested against eight boxes in
// one go (AVX where the machine has it, GCC's vector extensions elsewhere), and each leaf holds
// its triangles in packets of four. Built by collapsing the binned-SAH binary BvhTree.
//
// The triangle test is watertight (Woop, Benthin & Wald 2013): the ray is sheared into its own
// frame and the edge functions are computed from the same rounded vertex coordinates in every
// triangle that shares the edge, so a ray cannot slip between two triangles. The lecture's
// Möller–Trumbore (intersectTriangleEdges) is the reference it is tested against.

#include <cstdint>
#include <optional>
#include <vector>

#include "kousen/accel/bvh_tree.h"
#include "kousen/geometry/triangle.h"
#include "kousen/math/lanes4.h"

namespace kousen {

class Bvh8 {
 public:
  Bvh8() = default;
  // `triangles` are the mesh's triangle indices to include (degenerate ones left out).
  Bvh8(const TriangleMesh& mesh, const std::vector<uint32_t>& triangles);

  std::optional<ShapeHit> intersect(const Ray& ray) const;
  bool occluded(const Ray& ray) const;

  size_t memoryBytes() const;
  // The expected cost of a ray through the root box, in box tests of a node plus triangle tests
  // of a packet: each weighted by the probability (surface area) of entering it. The measure
  // Embree's statistics print, so the two trees can be compared.
  double sahCost() const { return sahCost_; }
  // The box of all the triangles in the tree (empty for none).
  const Bounds3& bounds() const { return bounds_; }

  typedef float V8 __attribute__((vector_size(32)));
  typedef int32_t M8 __attribute__((vector_size(32)));
  using V4 = Float4;
  using M4 = Int4;

  // A child reference: an inner node's byte offset in the node array over 8 (≥ 0), or a leaf
  // as ~(first packet · 16 + packets).
  struct alignas(32) Node {
    V8 bounds[6];  // lo x, y, z, then hi x, y, z of the children; unused slots are empty boxes
    int32_t child[8];
  };

  struct alignas(16) Packet {
    V4 p[3][3];  // p[k][axis]: vertex k of the four triangles; unused lanes are NaN
    uint32_t index[4];
  };

 private:
  struct LeafPackets {
    uint32_t begin, count;  // the leaf's slots in the binary tree's order()
    uint32_t firstPacket;   // where its packets go
  };
  // Lays out the eight-wide node `into` over the binary subtree at binaryNode (and, recursively,
  // its inner children), listing the leaves and counting their packets.
  void collapse(const BvhTree& tree, uint32_t binaryNode, uint32_t into,
                std::vector<LeafPackets>& leaves, size_t& packets);
  void fill(const BvhTree& tree, const std::vector<uint32_t>& triangles, const TriangleMesh& mesh,
            const LeafPackets& leaf);

  friend struct Bvh8Access;  // the tests' view of the arrays (tests/test_bvh.cpp)

  BvhTree::Array<Node> nodes_;
  BvhTree::Array<Packet> packets_;
  Bounds3 bounds_;
  double sahCost_ = 0;
};

}  // namespace kousen
