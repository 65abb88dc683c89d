#include "kousen/accel/bvh.h"

#include <algorithm>
#include <stdexcept>

#include "kousen/accel/mesh_shape.h"
#include "kousen/geometry/plane.h"
#include "kousen/geometry/sphere.h"

namespace kousen {

BvhAggregate::BvhAggregate(std::vector<Primitive> primitives) : primitives_(std::move(primitives)) {
  Bvh8::Contents contents;
  uint64_t nextId = 0;
  for (uint32_t i = 0; i < primitives_.size(); ++i) {
    const Shape* shape = primitives_[i].shape;
    if (const auto* mesh = dynamic_cast<const MeshShape*>(shape)) {
      meshFirstId_.push_back(uint32_t(nextId));
      meshPrimitive_.push_back(i);
      contents.meshes.push_back({&mesh->mesh(), mesh->trianglesWithArea(), uint32_t(nextId)});
      nextId += mesh->mesh().triangleCount();
      if (nextId > UINT32_MAX) throw std::length_error("2^32 triangles or more in one scene");
    } else if (const auto* sphere = dynamic_cast<const Sphere*>(shape);
               sphere && !sphere->moves()) {
      spherePrimitive_.push_back(i);
      contents.spheres.push_back({sphere->center(), sphere->radius()});
    } else if (const auto* plane = dynamic_cast<const Plane*>(shape)) {
      planes_.push_back({plane, i});
    } else if (!shape->bounds().isBounded()) {
      unbounded_.push_back(i);
    } else {
      shapePrimitive_.push_back(i);
      contents.shapes.push_back(shape);
    }
  }
  tree_ = Bvh8(contents);
}

Hit BvhAggregate::hit(const Bvh8::ItemHit& h) const {
  ShapeHit shapeHit = h.hit;
  uint32_t primitive;
  switch (h.kind) {
    case Bvh8::Kind::kTriangle: {
      const size_t m = size_t(std::upper_bound(meshFirstId_.begin(), meshFirstId_.end(), h.id) -
                              meshFirstId_.begin()) -
                       1;
      primitive = meshPrimitive_[m];
      shapeHit.index = h.id - meshFirstId_[m];
      break;
    }
    case Bvh8::Kind::kSphere:
      primitive = spherePrimitive_[h.id];
      break;
    default:
      primitive = shapePrimitive_[h.id];
      break;
  }
  return {shapeHit, &primitives_[primitive]};
}

std::optional<Hit> BvhAggregate::intersect(const Ray& ray) const {
  Ray r = ray;
  Hit best;
  for (const auto& [plane, i] : planes_)
    if (const auto h = plane->intersect(r)) r.tMax = h->t, best = {*h, &primitives_[i]};
  for (uint32_t i : unbounded_)
    if (const auto h = primitives_[i].shape->intersect(r))
      r.tMax = h->t, best = {*h, &primitives_[i]};
  // A tree of triangles alone (a Cornell box, a model) takes the mesh kernel's own walk.
  if (tree_.onlyTriangles()) {
    if (const auto h = tree_.intersect(r)) return hit({*h, Bvh8::Kind::kTriangle, h->index});
  } else if (const auto h = tree_.intersectItems(r)) {
    return hit(*h);
  }
  if (!best.primitive) return std::nullopt;
  return best;
}

bool BvhAggregate::occluded(const Ray& ray) const {
  for (const auto& [plane, i] : planes_)
    if (plane->intersect(ray)) return true;
  for (uint32_t i : unbounded_)
    if (primitives_[i].shape->occluded(ray)) return true;
  return tree_.onlyTriangles() ? tree_.occluded(ray) : tree_.occludedItems(ray);
}

std::vector<const Primitive*> BvhAggregate::primitives() const {
  std::vector<const Primitive*> all;
  for (const Primitive& p : primitives_) all.push_back(&p);
  return all;
}

BvhAggregate::Census BvhAggregate::census() const {
  return {meshPrimitive_.size(), spherePrimitive_.size(), shapePrimitive_.size(), planes_.size(),
          unbounded_.size()};
}

}  // namespace kousen
