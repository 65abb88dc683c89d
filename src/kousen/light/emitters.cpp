#include "kousen/light/emitters.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kousen/geometry/triangle.h"
#include "kousen/light/spherical_triangle.h"
#include "kousen/math/cos_sin.h"
#include "kousen/math/frame.h"

namespace kousen {

Emitters::Emitters(const Aggregate& aggregate) {
  double total = 0;
  std::vector<float> cdf;
  for (const Primitive* p : aggregate.primitives()) {
    const uint32_t parts = p->shape->sampledParts();
    for (uint32_t k = 0; k < parts; ++k) {
      const Material* m = p->partMaterials ? p->partMaterials[k] : p->material;
      if (maxComponent(m->emission) <= 0) continue;
      const float area = p->shape->sampleArea(k, {0.5f, 0.5f}).area;
      if (!(area > 0) || !std::isfinite(area)) continue;  // a degenerate triangle emits nothing
      index_[p][k] = uint32_t(emitters_.size());
      Emitter& em = emitters_.emplace_back(
          Emitter{p, k, m, area, p->shape->triangle(k), {}, p->shape->spherical(k)});
      if (const auto& v = em.triangle)
        em.normal = normalize(cross((*v)[1] - (*v)[0], (*v)[2] - (*v)[0]));
      total += double(luminance(m->emission)) * area;
      cdf.push_back(float(total));
    }
  }
  for (float& c : cdf) c = float(c / total);
  if (!cdf.empty()) cdf.back() = 1;
  cdf_ = GuidedCdf(std::move(cdf));
}

double Emitters::sampledSolidAngle(const Emitter& em, const Vec3& from,
                                   std::array<Vec3, 3>* directions) {
  // Below about half a steradian, area sampling's density varies little over the triangle and
  // costs less, so it gives less noise per second (docs/performance.md); near a hemisphere the
  // spherical construction loses precision.
  constexpr double kMin = 0.5, kMax = 6.2;
  if (!em.triangle) return 0;
  // Every point of the triangle is at least its plane's distance h away, so Ω ≤ area / h²:
  // most receivers are decided without the spherical computation.
  // From v0 − from, which rounds relative to the distance rather than to the coordinates.
  const float h = std::abs(dot((*em.triangle)[0] - from, em.normal));
  if (double(em.area) < kMin * double(h) * double(h)) return 0;
  std::array<Vec3, 3> w;
  for (int k = 0; k < 3; ++k) {
    const Vec3 d = (*em.triangle)[k] - from;
    const float len = length(d);
    if (!(len > 0)) return 0;
    w[k] = d / len;
  }
  const double omega = sphericalTriangleArea(w[0], w[1], w[2]);
  if (!(omega >= kMin && omega <= kMax)) return 0;
  if (directions) *directions = w;
  return omega;
}

std::optional<Emitters::Cone> Emitters::cone(const Spherical& s, const Vec3& from) {
  const Vec3 toCenter = s.center - from;
  const float d2 = dot(toCenter, toCenter), r2 = s.radius * s.radius;
  if (!(d2 > r2 * (1 + 1e-4f))) return std::nullopt;  // inside, or on the surface
  const float d = std::sqrt(d2), sin2 = r2 / d2;
  // 1 − cos θmax as sin²/(1 + cos): exact also where the sphere is a speck (cos θmax near 1).
  return Cone{toCenter / d, d, sin2 / (1 + std::sqrt(1 - sin2))};
}

std::optional<Emitters::Sample> Emitters::sample(const Vec3& from, const Vec2& u,
                                                 float uChoice) const {
  if (emitters_.empty()) return std::nullopt;
  const bool reuse = !usesChoice();
  const float x = reuse ? u.x : uChoice;
  const uint32_t e = cdf_.find(x);
  Vec2 uArea = u;
  if (reuse) uArea.x = std::clamp((x - cdf_.lower(e)) / choice(e), 0.0f, 0.99999994f);
  const Emitter& em = emitters_[e];
  if (const auto c = em.sphere ? cone(*em.sphere, from) : std::nullopt) {
    // cos θ uniform in [cos θmax, 1]: every direction of the cone alike (pdf 1/solid angle).
    const float oneMinusCos = uArea.x * c->oneMinusCos;
    const float cosTheta = 1 - oneMinusCos;
    const float sinTheta = std::sqrt(std::max(0.0f, oneMinusCos * (2 - oneMinusCos)));
    const Vec2 phi = cosSinTurn(uArea.y);
    const Vec3 wi =
        normalize(Frame::fromZ(c->axis).fromLocal({sinTheta * phi.x, sinTheta * phi.y, cosTheta}));
    // The near intersection with the sphere, where the direction enters it.
    const float r = em.sphere->radius, along = c->distance * dot(wi, c->axis);
    const float across2 = std::max(0.0f, r * r - (c->distance * c->distance - along * along));
    const float t = along - std::sqrt(across2);
    const Vec3 p = from + wi * t;
    const Rgb radiance = em.material->emitted((p - em.sphere->center) / r, -wi);
    if (!(t > 0) || maxComponent(radiance) <= 0) return std::nullopt;
    return Sample{p, wi, t * t, radiance,
                  choice(e) / (2 * std::numbers::pi_v<float> * c->oneMinusCos)};
  }
  std::array<Vec3, 3> corners;
  if (const double omega = sampledSolidAngle(em, from, &corners); omega > 0) {
    const auto w = sampleSphericalTriangle(corners[0], corners[1], corners[2], omega, uArea);
    if (!w) return std::nullopt;
    const Vec3& n = em.normal;
    const float t = dot((*em.triangle)[0] - from, n) / dot(*w, n);
    const Rgb radiance = em.material->emitted(n, -*w);
    if (!(t > 0) || !std::isfinite(t) || maxComponent(radiance) <= 0) return std::nullopt;
    return Sample{from + *w * t, *w, t * t, radiance, float(choice(e) / omega)};
  }
  const AreaSample a =
      em.triangle ? sampleTriangle((*em.triangle)[0], (*em.triangle)[1], (*em.triangle)[2], uArea)
                  : em.primitive->shape->sampleArea(em.part, uArea);
  Vec3 wi = a.p - from;
  const float dist2 = dot(wi, wi);
  if (!(dist2 > 0)) return std::nullopt;
  wi = wi / std::sqrt(dist2);
  const float cosL = std::abs(dot(a.n, wi));
  const Rgb radiance = em.material->emitted(a.n, -wi);
  if (!(cosL > 0) || maxComponent(radiance) <= 0) return std::nullopt;
  return Sample{a.p, wi, dist2, radiance, choice(e) * dist2 / (cosL * em.area)};
}

float Emitters::pdf(const Primitive* primitive, uint32_t part, const Vec3& from,
                    const SurfaceInteraction& hit) const {
  const auto it = index_.find(primitive);
  if (it == index_.end()) return 0;
  const auto jt = it->second.find(part);
  if (jt == it->second.end()) return 0;
  const uint32_t e = jt->second;
  const Emitter& em = emitters_[e];
  if (const auto c = em.sphere ? cone(*em.sphere, from) : std::nullopt)
    return choice(e) / (2 * std::numbers::pi_v<float> * c->oneMinusCos);
  if (const double omega = sampledSolidAngle(em, from); omega > 0) return float(choice(e) / omega);
  const Vec3 w = hit.p - from;
  const float dist2 = dot(w, w);
  const float cosL = std::abs(dot(hit.ng, w)) / std::sqrt(dist2);
  return cosL > 0 ? choice(e) * dist2 / (cosL * emitters_[e].area) : 0;
}

}  // namespace kousen
