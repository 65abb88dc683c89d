#pragma once

#include <optional>

#include "kousen/material/material.h"
#include "kousen/material/microfacet.h"
#include "kousen/math/rgb.h"
#include "kousen/sampling/sampler.h"

namespace kousen {

struct BsdfSample {
  Vec3 wi;     // local frame
  Rgb weight;  // f·|cos θi| / pdf: what the path throughput is multiplied by
  float pdf;   // solid-angle density; for a delta lobe only its choice probability
  bool delta;  // a perfectly specular direction, which no other strategy can find
  enum class Event { kReflection, kRefraction, kPassThrough } event;
};

// The scattering of a Material at one point, seen from wo, for the path tracer. Directions are in
// the local shading frame: z is the shading normal on wo's side (wo.z > 0). The lobes, summed:
//   diffuse    (1 − τ)·k_d/π, scaled by (1 − F_c(θo))(1 − F_c(θi)) under a coat;
//   reflect    k_r (or a conductor's Fresnel term): a mirror, or microfacets (GGX or Beckmann,
//              the material's distribution) with α = roughness;
//   transmit   k_t times a dielectric by `ior` (Fresnel reflection and refraction): smooth, or
//              microfacets with α = roughness (Walter et al. 2007);
//   pass       τ: straight through;
//   coat       F_c, the coat's dielectric reflection: smooth or microfacets with the coat's
//              roughness.
// A direction is sampled by choosing a lobe in proportion to its weight at wo; the density of a
// non-delta direction is the mixture over all non-delta lobes, so MIS sees the whole BSDF.
// Transmission carries flux (no 1/η² radiance scaling), which cancels on the way out of a
// closed object and keeps the albedo of every lobe ≤ 1.
class Bsdf {
 public:
  // `entering`: wo is on the outside of the surface (the geometric normal's side), so that
  // refraction goes from vacuum into `ior`.
  Bsdf(const Material& m, const Vec2& uv, const Vec3& wo, bool entering);
  // The material is referred to, not copied: it must outlive the Bsdf.
  Bsdf(Material&&, const Vec2&, const Vec3&, bool) = delete;

  Rgb f(const Vec3& wi) const;      // the non-delta lobes
  float pdf(const Vec3& wi) const;  // density of sample() for non-delta directions
  // uLobe chooses the lobe, u the direction, uFresnel between a dielectric's reflection and
  // refraction. Nothing when the sampled direction leaves the hemisphere its lobe allows.
  std::optional<BsdfSample> sample(float uLobe, const Vec2& u, float uFresnel) const;
  // The same, drawing from `sampler` only the choices this BSDF has to make: a lobe when more
  // than one has weight, reflection or refraction when it transmits.
  std::optional<BsdfSample> sample(Sampler& sampler) const;

  bool empty() const { return !(total_ > 0); }
  bool hasNonDelta() const;  // whether light sampling can find anything

 private:
  enum Lobe { kDiffuse, kReflect, kTransmit, kPass, kCoat, kLobeCount };
  bool isDelta(int lobe) const;
  float choice(int lobe) const { return weight_[lobe] / total_; }
  Rgb reflectance(float cosI) const;  // the reflect lobe's Fresnel term
  float dielectricFresnel(float cosI) const { return fresnelDielectric(cosI, 1 / eta_); }

  const Material& m_;
  Vec3 wo_;
  Rgb kd_;
  float eta_;  // n_inside/n_outside of the transmit lobe as seen from wo: ior or 1/ior
  Microfacet microfacet_, coatMicrofacet_;
  bool rough_, coatRough_;
  bool lambertian_;  // the diffuse lobe alone, uncoated: the common case, kept short
  float weight_[kLobeCount];
  float total_;
  int lobes_;  // how many have weight
};

}  // namespace kousen
