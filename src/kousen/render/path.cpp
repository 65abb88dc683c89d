#include "kousen/render/path.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kousen/geometry/spawn.h"
#include "kousen/render/optics.h"
#include "kousen/render/sampling.h"

namespace kousen {

namespace {

constexpr float kInvPi = std::numbers::inv_pi_v<float>;
constexpr int kRouletteDepth = 3;

float powerHeuristic(float f, float g) { return f * f / (f * f + g * g); }

// Fresnel reflectance of unpolarized light at a smooth dielectric boundary; `r` = n1/n2 and
// cosI the cosine on the incoming side. 1 under total internal reflection.
float fresnelDielectric(float cosI, float r) {
  const float sin2T = r * r * (1 - cosI * cosI);
  if (sin2T >= 1) return 1;
  const float cosT = std::sqrt(1 - sin2T);
  const float rs = (r * cosI - cosT) / (r * cosI + cosT);
  const float rp = (cosI - r * cosT) / (cosI + r * cosT);
  return 0.5f * (rs * rs + rp * rp);
}

}  // namespace

PathIntegrator::PathIntegrator(const Scene& scene, Strategy strategy)
    : scene_(scene), strategy_(strategy), emitters_(*scene.aggregate) {}

Rgb PathIntegrator::directLight(const SurfaceInteraction& si, const Vec3& n, const Vec3& ng,
                                const Rgb& kd, float diffuseChoice, Sampler& sampler,
                                RayCounts& counts) const {
  Rgb sum{0.0f};
  for (const auto& light : scene_.lights) {  // delta lights: only light sampling finds them
    const LightSample ls = light->sample(si.p);
    const float cosine = dot(n, ls.wi);
    if (cosine <= 0 || dot(ng, ls.wi) <= 0) continue;
    ++counts.shadow;
    const Ray shadow = ls.atInfinity ? spawnRay(si, ls.wi) : spawnRayTo(si, ls.position);
    if (!scene_.aggregate->occluded(shadow)) sum += kd * kInvPi * ls.intensity * cosine;
  }
  if (strategy_ == Strategy::kBsdfOnly) return sum;
  const float envChoice = environmentChoice();
  if (envChoice == 0 && emitters_.empty()) return sum;
  // One light sample: the environment or an emitter, chosen with probability envChoice.
  float choose = sampler.get1D();
  const Vec2 u = sampler.get2D();
  Vec3 wi, target;
  Rgb le;
  float pdf;
  bool atInfinity;
  if (choose < envChoice) {
    const EnvironmentMap::Sample es = scene_.environment->sample(u);
    wi = es.wi, le = es.radiance, pdf = envChoice * es.pdf, atInfinity = true;
  } else {
    choose = envChoice > 0 ? (choose - envChoice) / (1 - envChoice) : choose;
    const auto ls = emitters_.sample(si.p, std::min(choose, 0.99999994f), u);
    if (!ls) return sum;
    wi = ls->wi, le = ls->radiance, pdf = (1 - envChoice) * ls->pdf, atInfinity = false;
    target = ls->p;
  }
  const float cosine = dot(n, wi);
  if (!(pdf > 0) || cosine <= 0 || dot(ng, wi) <= 0 || maxComponent(le) <= 0) return sum;
  ++counts.shadow;
  Ray shadow = atInfinity ? spawnRay(si, wi) : spawnRayTo(si, target);
  if (!atInfinity) shadow.tMax = 1 - 1e-4f;  // stop short of the emitter itself
  if (scene_.aggregate->occluded(shadow)) return sum;
  const float weight =
      strategy_ == Strategy::kMis ? powerHeuristic(pdf, diffuseChoice * cosine * kInvPi) : 1;
  return sum + kd * kInvPi * le * (cosine * weight / pdf);
}

Rgb PathIntegrator::li(const Ray& cameraRay, Sampler& sampler, RayCounts& counts) const {
  ++counts.camera;
  Rgb radiance{0.0f}, beta{1.0f};
  Ray ray = cameraRay;
  bool delta = true;  // the camera ray, and rays after a mirror or dielectric: no MIS
  float bsdfPdf = 0;  // solid-angle pdf of the last diffuse bounce (for MIS)
  Vec3 from = ray.o;  // where the current ray left
  for (int depth = 0;; ++depth) {
    const auto hit = scene_.aggregate->intersect(ray);
    if (!hit) {
      // The environment is light-sampled too: weigh its BSDF-found share as for emitters.
      float weight = 1;
      if (!delta && scene_.environment && strategy_ == Strategy::kLightOnly) weight = 0;
      if (!delta && scene_.environment && strategy_ == Strategy::kMis)
        weight = powerHeuristic(bsdfPdf, environmentChoice() * scene_.environment->pdf(ray.d));
      radiance += beta * scene_.escaped(ray.d) * weight;
      break;
    }
    const SurfaceInteraction si = hit->surface(ray);
    const Material& m = *hit->material();
    if (const Rgb le = m.emitted(si.ng, -ray.d); maxComponent(le) > 0) {
      float weight = 1;
      if (!delta && strategy_ == Strategy::kLightOnly)
        weight = emitters_.pdf(hit->primitive, hit->shapeHit.index, from, si) > 0 ? 0 : 1;
      else if (!delta && strategy_ == Strategy::kMis)
        weight = powerHeuristic(bsdfPdf,
                                (1 - environmentChoice()) *
                                    emitters_.pdf(hit->primitive, hit->shapeHit.index, from, si));
      radiance += beta * le * weight;
    }
    if (depth >= scene_.settings.maxDepth) break;

    const Vec3 d = normalize(ray.d);
    const Vec3 n = faceForward(si.ns, -d), ng = faceForward(si.ng, -d);
    const Rgb kd = (Rgb{1.0f} - m.transparency) * m.diffuseAt(si.uv);
    const Rgb kr = m.reflectAt(-dot(d, n));
    const float wd = luminance(kd), wr = luminance(kr), wt = luminance(m.transmit),
                wp = luminance(m.transparency);
    const float total = wd + wr + wt + wp;
    if (!(total > 0)) break;
    if (wd > 0) radiance += beta * directLight(si, n, ng, kd, wd / total, sampler, counts);

    const float u = sampler.get1D() * total;
    // Rough mirrors and dielectrics scatter into a Phong lobe about the ideal direction, as a
    // normalized lobe (throughput k unchanged); a direction past the surface keeps the ideal.
    auto glossy = [&](const Vec3& ideal, bool below) {
      if (m.roughness <= 0) return ideal;
      const Vec3 w = cosinePowerLobe(ideal, roughnessToExponent(m.roughness), sampler.get2D());
      return (dot(w, ng) < 0) == below ? w : ideal;
    };
    Vec3 wi;
    if (u < wd) {
      wi = cosineHemisphere(n, sampler.get2D());
      if (dot(wi, ng) <= 0) break;  // the shading normal leans past the surface
      beta *= kd * (total / wd);    // f·cos/pdf = (kd/π)·cos / ((wd/total)·cos/π)
      bsdfPdf = wd / total * dot(wi, n) * kInvPi;
      delta = false;
      ++counts.reflection;
    } else if (u < wd + wr) {
      wi = glossy(reflect(d, n), false);
      beta *= kr * (total / wr);
      delta = true;
      ++counts.reflection;
    } else if (u < wd + wr + wt) {
      // Reflect or refract in proportion to the Fresnel terms: the choice cancels them.
      const bool entering = dot(d, si.ng) < 0;
      const float r = entering ? 1 / m.ior : m.ior;
      const auto refracted = refract(d, n, r);
      const float fr = refracted ? fresnelDielectric(-dot(d, n), r) : 1;
      if (sampler.get1D() < fr) {
        wi = glossy(reflect(d, n), false);
        ++counts.reflection;
      } else {
        wi = glossy(normalize(*refracted), true);
        ++counts.refraction;
      }
      beta *= m.transmit * (total / wt);
      delta = true;
    } else {
      wi = d;
      beta *= m.transparency * (total / wp);
      delta = true;
      ++counts.transparency;
    }
    if (depth + 1 >= kRouletteDepth) {
      const float survive = std::min(1.0f, maxComponent(beta));
      if (!(survive > 0) || sampler.get1D() >= std::max(survive, 0.05f)) break;
      beta = beta / std::max(survive, 0.05f);
    }
    from = si.p;
    ray = spawnRay(si, wi);
  }
  return radiance;
}

}  // namespace kousen
