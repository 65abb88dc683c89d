#pragma once

#include <vector>

#include "kousen/accel/aggregate.h"
#include "kousen/accel/bvh_tree.h"

namespace kousen {

// The scene's aggregate: a BvhTree over the bounded primitives; unbounded primitives (planes)
// are kept aside and tested one by one.
class BvhAggregate final : public Aggregate {
 public:
  explicit BvhAggregate(std::vector<Primitive> primitives);

  std::optional<Hit> intersect(const Ray& ray) const override;
  bool occluded(const Ray& ray) const override;
  std::vector<const Primitive*> primitives() const override;

  const BvhTree& tree() const { return tree_; }
  // In tree order: the tree's leaf slot i holds bounded()[i].
  const std::vector<Primitive>& bounded() const { return bounded_; }
  const std::vector<Primitive>& unbounded() const { return unbounded_; }

 private:
  BvhTree tree_;
  std::vector<Primitive> bounded_, unbounded_;
};

}  // namespace kousen
