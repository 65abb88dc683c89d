#include "kousen/geometry/sphere.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kousen/math/float_bits.h"

namespace kousen {

std::optional<ShapeHit> Sphere::intersect(const Ray& ray) const {
  // The lecture's quadratic A·t² + 2B·t + C = 0 with A = D², B = D·(E−Pc), C = (E−Pc)² − r²
  // and discriminant B² − AC. Two rewrites keep it exact in float where the textbook form
  // cancels catastrophically: B² − AC = A·(r² − |f − (B/A)·D|²) (the squared distance from the
  // centre to the line, Hearn & Baker), and the roots as q/A and C/q with q = −B − sign(B)·√disc.
  const Vec3 center = centerAt(ray.time);
  const Vec3 f = ray.o - center;
  const float A = dot(ray.d, ray.d);
  const float B = dot(ray.d, f);
  const float lenF = length(f);
  const float C = (lenF - radius_) * (lenF + radius_);
  const Vec3 l = f - ray.d * (B / A);
  const float disc = A * (radius_ - length(l)) * (radius_ + length(l));
  if (disc < 0) return std::nullopt;
  const float q = -B - std::copysign(std::sqrt(disc), B);
  if (q == 0) return std::nullopt;  // only when A·C = 0 too: a ray starting on the surface
  float t0 = C / q, t1 = q / A;
  if (t0 > t1) std::swap(t0, t1);

  // A root within rounding error of zero is the surface the ray starts from: C's error grows
  // with the coordinates' magnitude, and t inherits it divided by |q|.
  const float scale = lenF + maxComponent(abs(ray.o)) + maxComponent(abs(center));
  const float tError = gamma(8) * (lenF + radius_) * scale / std::abs(q);
  const float t = t0 > tError ? t0 : t1;  // from inside, the near root is behind: take the far
  if (!(t > tError) || !(t < ray.tMax)) return std::nullopt;
  return ShapeHit{t};
}

SurfaceInteraction Sphere::surface(const Ray& ray, const ShapeHit& hit, bool uv) const {
  const Vec3 center = centerAt(ray.time);
  Vec3 local = ray.at(hit.t) - center;
  local *= radius_ / length(local);  // re-project onto the surface: error is then a few ulps
  SurfaceInteraction si;
  si.p = center + local;
  si.pError = gamma(5) * abs(local) + gamma(2) * (abs(center) + abs(local));
  si.ng = si.ns = local / radius_;  // the lecture's N = P − Pc, normalized
  if (!uv) return si;
  // Spherical coordinates as texture coordinates: u around the y axis, v from the south pole.
  const float phi = std::atan2(local.z, local.x);
  const float theta = std::acos(std::clamp(local.y / radius_, -1.0f, 1.0f));
  si.uv = {0.5f + phi * float(0.5 / M_PI), 1.0f - theta * float(1 / M_PI)};
  return si;
}

Bounds3 Sphere::bounds() const {  // swept over the shutter
  const Vec3 end = center_ + motion_;
  return {min(center_, end) - Vec3{radius_}, max(center_, end) + Vec3{radius_}};
}

AreaSample Sphere::sampleArea(uint32_t, const Vec2& u) const {
  // Archimedes: z uniform in [−1, 1] and φ uniform is uniform on the sphere.
  const float z = 1 - 2 * u.x, r = std::sqrt(std::max(0.0f, 1 - z * z));
  const float phi = 2 * std::numbers::pi_v<float> * u.y;
  const Vec3 n{r * std::cos(phi), r * std::sin(phi), z};
  return {center_ + n * radius_, n, 4 * std::numbers::pi_v<float> * radius_ * radius_};
}

}  // namespace kousen
