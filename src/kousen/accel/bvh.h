#pragma once

#include <utility>
#include <vector>

#include "kousen/accel/aggregate.h"
#include "kousen/accel/bvh8.h"

namespace kousen {

class Plane;

// The scene's aggregate: one eight-wide tree (accel/bvh8.h) over everything bounded, so that a
// ray meets every object in one traversal. Meshes placed directly have their triangles in it,
// packed four at a time as in a mesh's own tree; spheres that stay put are packed four at a
// time too; every other bounded shape (instances, metaball groups, moving spheres) is tested
// through its own intersect() from the leaf that holds it. Unbounded planes are kept aside and
// tested one by one, without an indirect call.
class BvhAggregate final : public Aggregate {
 public:
  explicit BvhAggregate(std::vector<Primitive> primitives);

  std::optional<Hit> intersect(const Ray& ray) const override;
  bool occluded(const Ray& ray) const override;
  std::vector<const Primitive*> primitives() const override;

  const Bvh8& tree() const { return tree_; }
  // How many primitives are held in the tree as triangles and as spheres, as other shapes, as
  // planes beside it, and as other unbounded shapes beside it.
  struct Census {
    size_t meshes, spheres, shapes, planes, unbounded;
  };
  Census census() const;

 private:
  Hit hit(const Bvh8::ItemHit& h) const;

  std::vector<Primitive> primitives_;
  Bvh8 tree_;
  // Whose an item of the tree is: a triangle's, the mesh whose ids begin at or below its own
  // (meshFirstId_ ascending); a sphere's or a shape's, by its place in its list.
  std::vector<uint32_t> meshFirstId_, meshPrimitive_, spherePrimitive_, shapePrimitive_;
  std::vector<std::pair<const Plane*, uint32_t>> planes_;
  std::vector<uint32_t> unbounded_;
};

}  // namespace kousen
