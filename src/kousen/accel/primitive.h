#pragma once

#include "kousen/geometry/shape.h"

namespace kousen {

struct Material;

// A shape placed in the scene with what it is made of: one material, or (for a mesh whose
// faces differ) one per part, indexed by ShapeHit::index.
struct Primitive {
  const Shape* shape;
  const Material* material;
  const Material* const* partMaterials = nullptr;
};

// The nearest hit a query found.
struct Hit {
  ShapeHit shapeHit{kInfinity};
  const Primitive* primitive = nullptr;

  // `uv`: whether the texture coordinates are needed (Material::usesUv).
  SurfaceInteraction surface(const Ray& ray, bool uv) const {
    SurfaceInteraction si = primitive->shape->surface(ray, shapeHit, uv);
    si.time = ray.time;
    return si;
  }
  const Material* material() const {
    return primitive->partMaterials ? primitive->partMaterials[shapeHit.index]
                                    : primitive->material;
  }
};

}  // namespace kousen
