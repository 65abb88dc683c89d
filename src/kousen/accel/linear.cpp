#include "kousen/accel/linear.h"

namespace kousen {

std::optional<Hit> LinearAggregate::intersect(const Ray& ray) const {
  Ray r = ray;
  Hit best;
  for (const Primitive& prim : primitives_) {
    if (auto h = prim.shape->intersect(r)) {
      r.tMax = h->t;  // later candidates must be nearer
      best = {*h, &prim};
    }
  }
  if (!best.primitive) return std::nullopt;
  return best;
}

bool LinearAggregate::occluded(const Ray& ray) const {
  for (const Primitive& prim : primitives_)
    if (prim.shape->occluded(ray)) return true;
  return false;
}

}  // namespace kousen
