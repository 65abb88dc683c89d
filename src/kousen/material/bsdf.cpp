#include "kousen/material/bsdf.h"

#include <cmath>
#include <numbers>

#include "kousen/material/optics.h"
#include "kousen/sampling/warp.h"

namespace kousen {

namespace {

constexpr float kInvPi = std::numbers::inv_pi_v<float>;
// Below this α a microfacet lobe is the smooth (delta) one: narrower lobes only lose precision.
constexpr float kMinAlpha = 1e-4f;

Vec3 mirror(const Vec3& wo) { return {-wo.x, -wo.y, wo.z}; }
using Event = BsdfSample::Event;
constexpr Event kReflected = Event::kReflection, kRefracted = Event::kRefraction;

Vec3 reflectAbout(const Vec3& wo, const Vec3& h) { return 2 * dot(wo, h) * h - wo; }

}  // namespace

Bsdf::Bsdf(const Material& m, const Vec2& uv, const Vec3& wo, bool entering)
    : m_(m),
      wo_(wo),
      kd_((Rgb{1.0f} - m.transparency) * m.diffuseAt(uv)),
      eta_(entering ? m.ior : 1 / m.ior),
      microfacet_(m.distribution, m.roughness),
      coatMicrofacet_(m.distribution, m.coat.roughness),
      // A dielectric of index 1 bends nothing: its refraction is the straight line at any α.
      rough_(m.roughness >= kMinAlpha && std::abs(m.ior - 1) > 1e-4f),
      coatRough_(m.coat.roughness >= kMinAlpha) {
  const float fc = m.coatFresnel(wo.z);
  weight_[kDiffuse] = luminance(kd_) * (1 - fc);
  weight_[kReflect] = luminance(reflectance(wo.z));
  weight_[kTransmit] = luminance(m.transmit);
  weight_[kPass] = luminance(m.transparency);
  weight_[kCoat] = m.coated() ? fc : 0;
  total_ = 0, lobes_ = 0;
  for (float w : weight_) total_ += w, lobes_ += w > 0;
  lambertian_ = lobes_ == 1 && weight_[kDiffuse] > 0 && !m.coated();
}

Rgb Bsdf::reflectance(float cosI) const { return m_.reflectAt(cosI); }

bool Bsdf::isDelta(int lobe) const {
  switch (lobe) {
    case kDiffuse:
      return false;
    case kReflect:
      return m_.roughness < kMinAlpha;
    case kTransmit:
      return !rough_;
    case kCoat:
      return !coatRough_;
    default:
      return true;
  }
}

bool Bsdf::hasNonDelta() const {
  for (int i = 0; i < kLobeCount; ++i)
    if (weight_[i] > 0 && !isDelta(i)) return true;
  return false;
}

Rgb Bsdf::f(const Vec3& wi) const {
  const Vec3& wo = wo_;
  Rgb sum{0.0f};
  if (wo.z <= 0 || wi.z == 0) return sum;
  if (lambertian_) return wi.z > 0 ? kd_ * kInvPi : sum;
  if (wi.z > 0) {
    if (weight_[kDiffuse] > 0)
      sum += kd_ * (kInvPi * (1 - m_.coatFresnel(wo.z)) * (1 - m_.coatFresnel(wi.z)));
    const Vec3 h = normalize(wo + wi);
    const float cosH = dot(wo, h);
    if (!(cosH > 0)) return sum;
    auto microfacet = [&](const Microfacet& g) { return g.d(h) * g.g(wo, wi) / (4 * wo.z * wi.z); };
    if (weight_[kReflect] > 0 && !isDelta(kReflect))
      sum += reflectance(cosH) * microfacet(microfacet_);
    if (weight_[kTransmit] > 0 && rough_)
      sum += m_.transmit * (dielectricFresnel(cosH) * microfacet(microfacet_));
    if (weight_[kCoat] > 0 && coatRough_)
      sum += Rgb{m_.coatFresnel(cosH) * microfacet(coatMicrofacet_)};
    return sum;
  }
  if (!(weight_[kTransmit] > 0 && rough_)) return sum;
  // Refraction: the generalized half vector, on the outside of the macro-surface.
  Vec3 h = normalize(wo + wi * eta_);
  if (h.z < 0) h = -h;
  const float cosO = dot(wo, h), cosI = dot(wi, h);
  if (!(cosO > 0) || !(cosI < 0)) return sum;  // microfacets facing away from wo or wi
  const float denom = (cosI + cosO / eta_) * (cosI + cosO / eta_);
  const float t = 1 - dielectricFresnel(cosO);
  return m_.transmit * (t * microfacet_.d(h) * microfacet_.g(wo, wi) *
                        std::abs(cosI * cosO / (wi.z * wo.z * denom)));
}

float Bsdf::pdf(const Vec3& wi) const {
  const Vec3& wo = wo_;
  if (empty() || wo.z <= 0 || wi.z == 0) return 0;
  if (lambertian_) return wi.z > 0 ? wi.z * kInvPi : 0;
  float p = 0;
  if (wi.z > 0) {
    if (weight_[kDiffuse] > 0) p += choice(kDiffuse) * wi.z * kInvPi;
    const Vec3 h = normalize(wo + wi);
    const float cosH = dot(wo, h);
    if (!(cosH > 0)) return p;
    auto reflection = [&](const Microfacet& g) { return g.visibleD(wo, h) / (4 * cosH); };
    if (weight_[kReflect] > 0 && !isDelta(kReflect))
      p += choice(kReflect) * reflection(microfacet_);
    if (weight_[kTransmit] > 0 && rough_)
      p += choice(kTransmit) * dielectricFresnel(cosH) * reflection(microfacet_);
    if (weight_[kCoat] > 0 && coatRough_) p += choice(kCoat) * reflection(coatMicrofacet_);
    return p;
  }
  if (!(weight_[kTransmit] > 0 && rough_)) return 0;
  Vec3 h = normalize(wo + wi * eta_);
  if (h.z < 0) h = -h;
  const float cosO = dot(wo, h), cosI = dot(wi, h);
  if (!(cosO > 0) || !(cosI < 0)) return 0;
  const float denom = (cosI + cosO / eta_) * (cosI + cosO / eta_);
  return choice(kTransmit) * (1 - dielectricFresnel(cosO)) * microfacet_.visibleD(wo, h) *
         (-cosI / denom);
}

std::optional<BsdfSample> Bsdf::sample(Sampler& sampler) const {
  const float uLobe = lobes_ > 1 ? sampler.get1D() : 0.5f;
  const Vec2 u = sampler.get2D();
  return sample(uLobe, u, weight_[kTransmit] > 0 ? sampler.get1D() : 0.5f);
}

std::optional<BsdfSample> Bsdf::sample(float uLobe, const Vec2& u, float uFresnel) const {
  const Vec3& wo = wo_;
  if (empty() || wo.z <= 0) return std::nullopt;
  if (lambertian_) {  // f·cos θ / pdf is k_d itself
    const Vec3 wi = cosineHemisphere(u);
    if (!(wi.z > 0)) return std::nullopt;
    return BsdfSample{wi, kd_, wi.z * kInvPi, false, kReflected};
  }
  int lobe = kLobeCount - 1;
  float x = uLobe * total_;
  for (int i = 0; i < kLobeCount; x -= weight_[i++])
    if (x < weight_[i]) {
      lobe = i;
      break;
    }
  while (weight_[lobe] <= 0) --lobe;  // rounding past the last weighted lobe
  const float p = choice(lobe);
  if (isDelta(lobe)) {
    switch (lobe) {
      case kReflect:
        return BsdfSample{mirror(wo), reflectance(wo.z) / p, p, true, kReflected};
      case kCoat:
        return BsdfSample{mirror(wo), Rgb{m_.coatFresnel(wo.z) / p}, p, true, kReflected};
      case kPass:
        return BsdfSample{-wo, m_.transparency / p, p, true, Event::kPassThrough};
      default: {  // smooth dielectric: reflection or refraction in proportion to Fresnel
        const auto refracted = refract(-wo, Vec3{0, 0, 1}, 1 / eta_);
        const float fr = refracted ? dielectricFresnel(wo.z) : 1;
        const bool reflects = uFresnel < fr;
        return BsdfSample{reflects ? mirror(wo) : normalize(*refracted), m_.transmit / p,
                          p * (reflects ? fr : 1 - fr), true, reflects ? kReflected : kRefracted};
      }
    }
  }
  Vec3 wi;
  if (lobe == kDiffuse) {
    wi = cosineHemisphere(u);
  } else {
    const Vec3 h = (lobe == kCoat ? coatMicrofacet_ : microfacet_).sampleVisible(wo, u);
    wi = reflectAbout(wo, h);
    if (lobe == kTransmit && uFresnel >= dielectricFresnel(dot(wo, h))) {
      const auto refracted = refract(-wo, h, 1 / eta_);
      if (!refracted) return std::nullopt;
      wi = normalize(*refracted);
      if (wi.z >= 0) return std::nullopt;
    } else if (wi.z <= 0) {
      return std::nullopt;
    }
  }
  const float density = pdf(wi);
  if (!(density > 0)) return std::nullopt;
  return BsdfSample{wi, f(wi) * (std::abs(wi.z) / density), density, false,
                    wi.z > 0 ? kReflected : kRefracted};
}

}  // namespace kousen
