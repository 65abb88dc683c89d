#pragma once

#include <cstdint>
#include <vector>

#include "kousen/accel/aggregate.h"

namespace kousen {

// A binary bounding volume hierarchy over the bounded primitives, built top-down with a binned
// surface area heuristic; unbounded primitives (planes) are kept aside and tested one by one.
// Traversal is front to back: the child nearer along the ray is visited first, and subtrees
// beyond the closest hit so far are skipped.
class BvhAggregate final : public Aggregate {
 public:
  explicit BvhAggregate(std::vector<Primitive> primitives);

  std::optional<Hit> intersect(const Ray& ray) const override;
  bool occluded(const Ray& ray) const override;

  struct Stats {
    size_t nodes = 0, leaves = 0, maxLeafSize = 0, depth = 0;
    double sahCost = 0;  // expected cost of a random ray, in units of one primitive test
    double buildSeconds = 0;
  };
  const Stats& stats() const { return stats_; }

  // Node layout, exposed for the invariant checks in the tests.
  struct Node {
    Bounds3 bounds;
    uint32_t offset;  // leaf: first primitive; interior: index of the second child
    uint16_t count;   // leaf: number of primitives; 0 for an interior node
    uint8_t axis;     // interior: the split axis, for front-to-back order
  };
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Primitive>& bounded() const { return bounded_; }
  const std::vector<Primitive>& unbounded() const { return unbounded_; }

 private:
  struct BuildItem;
  uint32_t build(std::vector<BuildItem>& items, size_t begin, size_t end, size_t depth);

  std::vector<Node> nodes_;
  std::vector<Primitive> bounded_, unbounded_;
  Stats stats_;
};

}  // namespace kousen
