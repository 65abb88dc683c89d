#include "kousen/accel/bvh.h"

namespace kousen {

BvhAggregate::BvhAggregate(std::vector<Primitive> primitives) {
  std::vector<Primitive> bounded;
  std::vector<Bounds3> boxes;
  for (const Primitive& p : primitives) {
    const Bounds3 b = p.shape->bounds();
    if (b.isBounded()) {
      bounded.push_back(p);
      boxes.push_back(b);
    } else {
      unbounded_.push_back(p);
    }
  }
  tree_ = BvhTree(boxes);
  bounded_.reserve(bounded.size());
  for (uint32_t i : tree_.order()) bounded_.push_back(bounded[i]);  // leaves index slots directly
}

std::optional<Hit> BvhAggregate::intersect(const Ray& ray) const {
  // A scene that is one mesh (a Cornell box, a model) goes straight to the mesh's own tree,
  // whose root box is the one the top level would test.
  if (bounded_.size() == 1 && unbounded_.empty()) {
    if (!isFinite(ray.o) || !isFinite(ray.d)) return std::nullopt;
    if (auto h = bounded_[0].shape->intersect(ray)) return Hit{*h, &bounded_[0]};
    return std::nullopt;
  }
  Ray r = ray;
  Hit best;
  auto test = [&](const Primitive& prim) {
    if (auto h = prim.shape->intersect(r)) r.tMax = h->t, best = {*h, &prim};
  };
  for (const Primitive& prim : unbounded_) test(prim);
  tree_.traverse(r, r.tMax, [&](uint32_t slot) {
    test(bounded_[slot]);
    return false;
  });
  if (!best.primitive) return std::nullopt;
  return best;
}

bool BvhAggregate::occluded(const Ray& ray) const {
  if (bounded_.size() == 1 && unbounded_.empty())
    return isFinite(ray.o) && isFinite(ray.d) && bounded_[0].shape->occluded(ray);
  for (const Primitive& prim : unbounded_)
    if (prim.shape->occluded(ray)) return true;
  bool hit = false;
  tree_.traverse(ray, ray.tMax,
                 [&](uint32_t slot) { return hit = bounded_[slot].shape->occluded(ray); });
  return hit;
}

std::vector<const Primitive*> BvhAggregate::primitives() const {
  std::vector<const Primitive*> all;
  for (const auto* part : {&bounded_, &unbounded_})
    for (const Primitive& p : *part) all.push_back(&p);
  return all;
}

}  // namespace kousen
