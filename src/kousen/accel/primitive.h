#pragma once

#include "kousen/geometry/shape.h"

namespace kousen {

struct Material;

// A shape placed in the scene with what it is made of.
struct Primitive {
  const Shape* shape;
  const Material* material;
};

// The nearest hit a query found.
struct Hit {
  ShapeHit shapeHit{kInfinity};
  const Primitive* primitive = nullptr;

  SurfaceInteraction surface(const Ray& ray) const {
    return primitive->shape->surface(ray, shapeHit);
  }
};

}  // namespace kousen
