#include "kousen/light/emitters.h"

#include <algorithm>
#include <cmath>

namespace kousen {

Emitters::Emitters(const Aggregate& aggregate) {
  double total = 0;
  for (const Primitive* p : aggregate.primitives()) {
    const uint32_t parts = p->shape->sampledParts();
    for (uint32_t k = 0; k < parts; ++k) {
      const Material* m = p->partMaterials ? p->partMaterials[k] : p->material;
      if (maxComponent(m->emission) <= 0) continue;
      const float area = p->shape->sampleArea(k, {0.5f, 0.5f}).area;
      if (!(area > 0) || !std::isfinite(area)) continue;  // a degenerate triangle emits nothing
      index_[p][k] = uint32_t(emitters_.size());
      emitters_.push_back({p, k, m, area});
      total += double(luminance(m->emission)) * area;
      cdf_.push_back(float(total));
    }
  }
  for (float& c : cdf_) c = float(c / total);
  if (!cdf_.empty()) cdf_.back() = 1;
}

std::optional<Emitters::Sample> Emitters::sample(const Vec3& from, float uChoice,
                                                 const Vec2& uArea) const {
  if (emitters_.empty()) return std::nullopt;
  const uint32_t e = uint32_t(std::min<size_t>(
      size_t(std::upper_bound(cdf_.begin(), cdf_.end(), uChoice) - cdf_.begin()), cdf_.size() - 1));
  const Emitter& em = emitters_[e];
  const AreaSample a = em.primitive->shape->sampleArea(em.part, uArea);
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
  const Vec3 w = hit.p - from;
  const float dist2 = dot(w, w);
  const float cosL = std::abs(dot(hit.ng, w)) / std::sqrt(dist2);
  return cosL > 0 ? choice(e) * dist2 / (cosL * emitters_[e].area) : 0;
}

}  // namespace kousen
