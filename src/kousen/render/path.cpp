#include "kousen/render/path.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kousen/geometry/spawn.h"

namespace kousen {

namespace {

constexpr int kRouletteDepth = 3;

float powerHeuristic(float f, float g) { return f * f / (f * f + g * g); }

}  // namespace

PathIntegrator::PathIntegrator(const Scene& scene, Strategy strategy)
    : scene_(scene), strategy_(strategy), emitters_(*scene.aggregate) {}

Rgb PathIntegrator::directLight(const SurfaceInteraction& si, const Frame& frame, const Vec3& ng,
                                const Bsdf& bsdf, Sampler& sampler, RayCounts& counts) const {
  // The BSDF towards wi, and its |cos θ|: nothing where the shading and geometric normals
  // disagree on which side wi is (light leaking through a bent shading normal).
  Vec3 local;
  auto scattered = [&](const Vec3& wi, float& cosine) {
    local = frame.toLocal(wi);
    if (local.z * dot(ng, wi) <= 0) return Rgb{0.0f};
    cosine = std::abs(local.z);
    return bsdf.f(local);
  };
  Rgb sum{0.0f};
  float cosine = 0;
  for (const auto& light : scene_.lights) {  // delta lights: only light sampling finds them
    const LightSample ls = light->sample(si.p);
    const Rgb f = scattered(ls.wi, cosine);
    if (maxComponent(f) <= 0) continue;
    ++counts.shadow;
    const Ray shadow = ls.atInfinity ? spawnRay(si, ls.wi) : spawnRayTo(si, ls.position);
    if (!scene_.aggregate->occluded(shadow)) sum += f * ls.intensity * cosine;
  }
  if (strategy_ == Strategy::kBsdfOnly) return sum;
  const float envChoice = environmentChoice();
  if (envChoice == 0 && emitters_.empty()) return sum;
  // One light sample: the environment or an emitter, chosen with probability envChoice. The
  // choice is drawn only when there is one to make.
  const bool choice = (envChoice > 0 && envChoice < 1) || emitters_.usesChoice();
  float choose = choice ? sampler.get1D() : 0;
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
    const auto ls = emitters_.sample(si.p, u, std::min(choose, 0.99999994f));
    if (!ls) return sum;
    wi = ls->wi, le = ls->radiance, pdf = (1 - envChoice) * ls->pdf, atInfinity = false;
    target = ls->p;
  }
  if (!(pdf > 0) || maxComponent(le) <= 0) return sum;
  const Rgb f = scattered(wi, cosine);
  if (maxComponent(f) <= 0) return sum;
  ++counts.shadow;
  Ray shadow = atInfinity ? spawnRay(si, wi) : spawnRayTo(si, target);
  if (!atInfinity) shadow.tMax = 1 - 1e-4f;  // stop short of the emitter itself
  if (scene_.aggregate->occluded(shadow)) return sum;
  const float weight = strategy_ == Strategy::kMis ? powerHeuristic(pdf, bsdf.pdf(local)) : 1;
  return sum + f * le * (cosine * weight / pdf);
}

Rgb PathIntegrator::li(const Ray& cameraRay, Sampler& sampler, RayCounts& counts,
                       Features* features) const {
  ++counts.camera;
  Rgb radiance{0.0f}, beta{1.0f};
  Ray ray = cameraRay;
  bool delta = true;  // the camera ray, and rays after a mirror or dielectric: no MIS
  float bsdfPdf = 0;  // solid-angle pdf of the last diffuse bounce (for MIS)
  Vec3 from = ray.o;  // where the current ray left
  // Whether the light sample of a vertex draws a choice first (in directLight), for knowing
  // which pair its environment sample will take.
  const bool lightChoice =
      (environmentChoice() > 0 && environmentChoice() < 1) || emitters_.usesChoice();
  for (int depth = 0;; ++depth) {
    // The environment sample of the vertex this ray finds reads a texel that is a cache miss
    // on a large map: asked for now, it arrives while the ray is traced.
    const bool prefetch = scene_.environment && environmentChoice() > 0;
    const Vec2 uLight = prefetch ? sampler.peek2D(lightChoice && !sampler.hasSpare()) : Vec2{};
    if (prefetch) scene_.environment->prefetch(uLight);
    const auto hit = scene_.aggregate->intersect(ray);
    if (prefetch && hit) scene_.environment->prefetchStart(uLight);
    if (!hit) {
      if (!scene_.environment) {
        radiance += beta * scene_.background;
        break;
      }
      // The environment is light-sampled too: weigh its BSDF-found share as for emitters.
      const EnvironmentMap::Lookup env = scene_.environment->lookup(ray.d);
      float weight = 1;
      if (!delta && strategy_ == Strategy::kLightOnly) weight = 0;
      if (!delta && strategy_ == Strategy::kMis)
        weight = powerHeuristic(bsdfPdf, environmentChoice() * env.pdf);
      radiance += beta * env.radiance * weight;
      break;
    }
    const Material& m = *hit->material();
    const SurfaceInteraction si = hit->surface(ray, m.usesUv());
    if (depth == 0 && features) *features = featuresAt(*hit, ray, si);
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
    const Frame frame = Frame::fromZ(n);
    const Bsdf bsdf(m, si.uv, frame.toLocal(-d), dot(d, si.ng) < 0);
    if (bsdf.empty()) break;
    if (bsdf.hasNonDelta()) radiance += beta * directLight(si, frame, ng, bsdf, sampler, counts);

    const auto bs = bsdf.sample(sampler);
    if (!bs) break;
    const Vec3 wi = frame.fromLocal(bs->wi);
    // A scattered direction on the other side of the surface than its lobe meant: the shading
    // normal leans past the geometry. (Delta lobes keep theirs, as the Whitted integrator does.)
    if (!bs->delta && bs->wi.z * dot(wi, ng) <= 0) break;
    beta *= bs->weight;
    bsdfPdf = bs->pdf;
    delta = bs->delta;
    switch (bs->event) {
      case BsdfSample::Event::kReflection:
        ++counts.reflection;
        break;
      case BsdfSample::Event::kRefraction:
        ++counts.refraction;
        break;
      case BsdfSample::Event::kPassThrough:
        ++counts.transparency;
        break;
    }
    if (depth + 1 >= kRouletteDepth) {
      const float survive = std::min(1.0f, std::sqrt(maxComponent(beta)));
      if (!(survive > 0) || sampler.get1D() >= std::max(survive, 0.05f)) break;
      beta = beta / std::max(survive, 0.05f);
    }
    from = si.p;
    ray = spawnRay(si, wi);
  }
  return radiance;
}

}  // namespace kousen
