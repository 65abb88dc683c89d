#pragma once

#include <vector>

#include "kousen/geometry/bvh_tree.h"
#include "kousen/geometry/shape.h"

namespace kousen {

// The lecture's third shape: the surface where a potential summed from balls equals a
// threshold. F(P) = Σ sᵢ·f(|P − Cᵢ|² / Rᵢ²), a ball having no influence beyond its radius Rᵢ;
// the surface is F = T and the inside F > T. Negative strengths subtract.
class Metaballs final : public Shape {
 public:
  struct Ball {
    Vec3 center;
    float radius;
    float strength;
  };
  // The kernel f as a polynomial in y = x² = r²/R², for y < 1 (f = 0 beyond).
  enum class Kernel {
    kQuartic,  // f = (1 − y)², POV-Ray's blob field: (1 − x²)²
    kWyvill,   // f = 1 − 22/9·y + 17/9·y² − 4/9·y³, Wyvill's soft objects
  };

  Metaballs(std::vector<Ball> balls, float threshold, Kernel kernel);

  // The first point along the ray where F − T changes sign. Along a ray each ball contributes a
  // polynomial in t (degree 4 for the quartic kernel, 6 for Wyvill's) on the interval where the
  // ray is inside its influence sphere, so F − T is piecewise polynomial: the pieces between
  // interval ends are searched in order with exact root isolation (math/polynomial.h).
  std::optional<ShapeHit> intersect(const Ray& ray) const override;
  // Normal N = −∇F/|∇F|, analytic.
  SurfaceInteraction surface(const Ray& ray, const ShapeHit& hit, bool uv) const override;
  Bounds3 bounds() const override { return bounds_; }

  // The field and its gradient at a point, in double precision (also for tests).
  double field(const Vec3& p) const;
  Vec3 gradient(const Vec3& p) const;
  float threshold() const { return threshold_; }

 private:
  std::vector<Ball> balls_;  // in the order of tree_'s leaf slots
  float threshold_;
  Kernel kernel_;
  BvhTree tree_;
  Bounds3 bounds_;
};

}  // namespace kousen
