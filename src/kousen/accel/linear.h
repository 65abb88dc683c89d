#pragma once

#include <vector>

#include "kousen/accel/aggregate.h"

namespace kousen {

// Every ray against every primitive: the lecture's procedure, O(N) per ray. It is also the
// reference that faster aggregates are tested against.
class LinearAggregate final : public Aggregate {
 public:
  explicit LinearAggregate(std::vector<Primitive> primitives)
      : primitives_(std::move(primitives)) {}

  std::optional<Hit> intersect(const Ray& ray) const override;
  bool occluded(const Ray& ray) const override;
  std::vector<const Primitive*> primitives() const override {
    std::vector<const Primitive*> all;
    for (const Primitive& p : primitives_) all.push_back(&p);
    return all;
  }

 private:
  std::vector<Primitive> primitives_;
};

}  // namespace kousen
