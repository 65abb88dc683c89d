#pragma once
// The lecture's "intersect the ray with every object, keep the smallest t" behind an interface,
// so that an acceleration structure can replace the brute-force loop without touching callers.

#include <optional>
#include <vector>

#include "kousen/accel/primitive.h"

namespace kousen {

class Aggregate {
 public:
  virtual ~Aggregate() = default;
  // Closest hit with 0 < t < ray.tMax.
  virtual std::optional<Hit> intersect(const Ray& ray) const = 0;
  // Any hit with 0 < t < ray.tMax (shadow rays): may stop at the first one found.
  virtual bool occluded(const Ray& ray) const = 0;
  // Every primitive, where the aggregate keeps it (Hit::primitive points to the same place).
  virtual std::vector<const Primitive*> primitives() const = 0;
};

}  // namespace kousen
