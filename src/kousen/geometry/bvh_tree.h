#pragma once
// A binary bounding volume hierarchy over boxes, independent of what the boxes hold: the
// scene's BvhAggregate puts primitives in it, a metaball group its balls. Built top-down with a
// binned surface area heuristic; traversed front to back.

#include <cstdint>
#include <span>
#include <vector>

#include "kousen/geometry/bounds.h"
#include "kousen/math/float_bits.h"
#include "kousen/util/huge_pages.h"

namespace kousen {

class BvhTree {
 public:
  struct Node {
    Bounds3 bounds;
    uint32_t offset;  // leaf: first slot in order(); interior: index of the second child
    uint16_t count;   // leaf: number of items; 0 for an interior node
    uint8_t axis;     // interior: the split axis, for front-to-back order
    // Interior, with Options::splitSahLeaves: the SAH would have made this node one leaf.
    bool sahLeaf;
  };

  struct Stats {
    size_t leaves = 0, maxLeafSize = 0, depth = 0;
    double sahCost = 0;  // expected cost of a ray through the root, in item tests
  };

  struct Options {
    size_t maxLeaf = 8;
    // Items are tested this many at a time (SIMD packets): the SAH then counts a leaf of n
    // items as ⌈n / packet⌉ tests, and prefers leaves that fill their packets. A power of two.
    size_t packet = 1;
    // Nodes the SAH would make leaves of more than `packet` items are split anyway, down to
    // leaves of one packet, and marked sahLeaf. A wide tree collapsed from this one keeps such a
    // node as one leaf, or opens it where a wide node has child slots to spare: eight boxes
    // cost one test whether they are all used or not.
    bool splitSahLeaves = false;
    // Optional, one per box: a leaf holds boxes of one kind only (a wide tree's leaf packets
    // are of one kind). Where the SAH would make a leaf of mixed kinds, the node is split by
    // kind instead; elsewhere kinds do not change the tree.
    std::span<const uint8_t> kinds = {};
  };

  BvhTree() = default;
  explicit BvhTree(std::span<const Bounds3> boxes) : BvhTree(boxes, Options{}) {}
  BvhTree(std::span<const Bounds3> boxes, const Options& options);

  template <class T>
  using Array = std::vector<T, HugePageAllocator<T>>;

  const Array<Node>& nodes() const { return nodes_; }
  // Leaves refer to slots of this array, which holds indices into the boxes given to the build.
  const Array<uint32_t>& order() const { return order_; }
  const Stats& stats() const { return stats_; }

  // Calls visit(slot) for every item in every leaf whose box the ray enters before tMax, nearer
  // subtrees first. `tMax` may shrink while visiting (closest-hit search); subtrees beyond it are
  // skipped. visit returns true to stop the traversal at once (any-hit search).
  template <class Visit>
  void traverse(const Ray& ray, const float& tMax, Visit&& visit) const;
  // Calls visit(slot) for every item in every leaf whose box contains p.
  template <class Visit>
  void visitContaining(const Vec3& p, Visit&& visit) const;

 private:
  struct Item;
  uint32_t build(std::span<Item> items, size_t begin, size_t end, size_t depth, Array<Node>& out,
                 Stats& stats) const;

  Array<Node> nodes_;
  Array<uint32_t> order_;
  Stats stats_;
  Options options_;
};

// Slab test: the entry distance if the ray crosses the box before tMax, else +inf. The exit is
// widened by the slab distances' rounding error so that hits on box faces are never lost. The
// comparisons are written so that a NaN slab distance (0·∞: a ray lying in a face's plane)
// leaves the interval as it is instead of rejecting the box.
inline float enterBox(const Bounds3& b, const Vec3& o, const Vec3& invD, float tMax) {
  float enter = 0, exit = tMax;
  for (int a = 0; a < 3; ++a) {
    float t0 = (b.lo[a] - o[a]) * invD[a], t1 = (b.hi[a] - o[a]) * invD[a];
    if (t0 > t1) std::swap(t0, t1);
    t1 *= 1 + 2 * gamma(3);
    enter = t0 > enter ? t0 : enter;
    exit = t1 < exit ? t1 : exit;
  }
  return enter <= exit ? enter : kInfinity;
}

template <class Visit>
void BvhTree::traverse(const Ray& ray, const float& tMax, Visit&& visit) const {
  if (nodes_.empty() || !isFinite(ray.o) || !isFinite(ray.d)) return;
  const Vec3 invD{1 / ray.d.x, 1 / ray.d.y, 1 / ray.d.z};
  const bool negative[3] = {ray.d.x < 0, ray.d.y < 0, ray.d.z < 0};
  constexpr int kStackSize = 128;  // the build bounds the depth (see bvh_tree.cpp)
  uint32_t stack[kStackSize];
  int top = 0;
  uint32_t node = 0;
  if (enterBox(nodes_[0].bounds, ray.o, invD, tMax) == kInfinity) return;
  while (true) {
    const Node& n = nodes_[node];
    if (n.count) {
      for (uint32_t slot = n.offset; slot < n.offset + n.count; ++slot)
        if (visit(slot)) return;
    } else {
      uint32_t first = node + 1, second = n.offset;
      if (negative[n.axis]) std::swap(first, second);
      const bool hitFirst = enterBox(nodes_[first].bounds, ray.o, invD, tMax) != kInfinity;
      const bool hitSecond = enterBox(nodes_[second].bounds, ray.o, invD, tMax) != kInfinity;
      if (hitFirst || hitSecond) {
        if (hitFirst && hitSecond) stack[top++] = second;
        node = hitFirst ? first : second;
        continue;
      }
    }
    // Pop until a node still in front of the closest hit so far.
    do {
      if (top == 0) return;
      node = stack[--top];
    } while (enterBox(nodes_[node].bounds, ray.o, invD, tMax) == kInfinity);
  }
}

template <class Visit>
void BvhTree::visitContaining(const Vec3& p, Visit&& visit) const {
  if (nodes_.empty()) return;
  uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const uint32_t index = stack[--top];
    const Node& n = nodes_[index];
    if (!n.bounds.contains(p)) continue;
    if (n.count) {
      for (uint32_t slot = n.offset; slot < n.offset + n.count; ++slot) visit(slot);
    } else {
      stack[top++] = n.offset;
      stack[top++] = index + 1;
    }
  }
}

}  // namespace kousen
