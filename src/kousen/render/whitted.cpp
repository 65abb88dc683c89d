#include "kousen/render/whitted.h"

#include <cmath>

#include "kousen/geometry/spawn.h"
#include "kousen/material/optics.h"
#include "kousen/sampling/warp.h"

namespace kousen {

namespace {
// A shadow ray crosses at most this many see-through surfaces before it is taken as blocked.
constexpr int kMaxShadowCrossings = 64;
}  // namespace

Rgb WhittedIntegrator::li(const Ray& cameraRay, Sampler& sampler, RayCounts& counts,
                          Features* features) const {
  ++counts.camera;
  Tree tree{.budget = scene_.settings.rayTreeBudget, .features = features};
  const Rgb c = trace(cameraRay, 0, Rgb{1.0f}, tree, sampler, counts);
  counts.truncatedTrees += tree.truncated;
  return c;
}

Rgb WhittedIntegrator::transmittance(Ray ray, const Vec3* lightPosition, RayCounts& counts) const {
  if (!scene_.hasShadowFilters) {
    ++counts.shadow;
    return Rgb{scene_.aggregate->occluded(ray) ? 0.0f : 1.0f};
  }
  // Walk the segment surface by surface, multiplying the filters of what it passes through.
  const float end = ray.tMax;  // how short of the light every piece stops
  Rgb t{1.0f};
  for (int crossing = 0; crossing < kMaxShadowCrossings; ++crossing) {
    ++counts.shadow;
    const auto hit = scene_.aggregate->intersect(ray);
    if (!hit) return t;
    t *= hit->material()->shadowFilter();
    if (maxComponent(t) <= 0) return Rgb{0.0f};
    const SurfaceInteraction si = hit->surface(ray, false);
    ray = lightPosition ? spawnRayTo(si, *lightPosition) : spawnRay(si, ray.d);
    if (lightPosition) ray.tMax = std::min(ray.tMax, end);
  }
  return Rgb{0.0f};
}

Rgb WhittedIntegrator::localShading(const SurfaceInteraction& si, const Material& m, const Vec3& n,
                                    const Vec3& toEye, Sampler& sampler, RayCounts& counts) const {
  // Ambient + Σ over lights of visibility · I · (k_d (N·L) + k_s (R·V)^n), Phong's R = reflect(−L).
  Rgb diffuse{0.0f}, specular{0.0f};
  const Rgb kd = m.diffuseAt(si.uv);
  // Under a coat the diffuse base sees only what the coat lets in, and sends out only what it
  // lets out: the path tracer's (1 − F(θo))(1 − F(θi)).
  const float coatOut = 1 - m.coatFresnel(dot(n, toEye));
  auto base = [&](float cosine) { return kd * (cosine * coatOut * (1 - m.coatFresnel(cosine))); };
  const Vec3 ng = faceForward(si.ng, toEye);
  for (const auto& light : scene_.lights) {
    const LightSample ls = light->sample(si.p);
    const float cosine = dot(n, ls.wi);
    if (cosine <= 0 || dot(ng, ls.wi) <= 0) continue;  // the light is behind the surface
    const Ray shadowRay = ls.atInfinity ? spawnRay(si, ls.wi) : spawnRayTo(si, ls.position);
    const Rgb visible = transmittance(shadowRay, ls.atInfinity ? nullptr : &ls.position, counts);
    if (maxComponent(visible) <= 0) continue;
    const Rgb incident = ls.intensity * visible;
    diffuse += base(cosine) * incident;
    const float rv = dot(reflect(-ls.wi, n), toEye);
    if (rv > 0 && maxComponent(m.specular) > 0)
      specular += m.specular * incident * std::pow(rv, m.shininess);
  }
  // An area light as a point light at a random point of it: I = L_e / pdf (solid angle), so
  // that the average over samples is k_d ∫ L_e cos dω, the point light's k_d I cos in the limit.
  const auto ls =
      emitters_.empty() ? std::nullopt : emitters_.sample(si.p, sampler.get2D(), sampler.get1D());
  if (ls) {
    const float cosine = dot(n, ls->wi);
    if (cosine > 0 && dot(ng, ls->wi) > 0) {
      Ray shadowRay = spawnRayTo(si, ls->p);
      shadowRay.tMax = 1 - 1e-4f;  // stop short of the emitter itself
      const Rgb incident = ls->radiance / ls->pdf * transmittance(shadowRay, &ls->p, counts);
      diffuse += base(cosine) * incident;
      const float rv = dot(reflect(-ls->wi, n), toEye);
      if (rv > 0 && maxComponent(m.specular) > 0)
        specular += m.specular * incident * std::pow(rv, m.shininess);
    }
  }
  // See-through surfaces show their own body colour only in the part that is not see-through.
  return (Rgb{1.0f} - m.transparency) * (m.ambientAt(si.uv) * scene_.ambient + diffuse) + specular +
         m.emitted(si.ng, toEye);
}

Rgb WhittedIntegrator::trace(const Ray& ray, int depth, const Rgb& weight, Tree& tree,
                             Sampler& sampler, RayCounts& counts) const {
  const auto hit = scene_.aggregate->intersect(ray);
  if (!hit) return scene_.escaped(ray.d);
  const Material& m = *hit->material();
  const SurfaceInteraction si = hit->surface(ray, m.usesUv());
  if (depth == 0 && tree.features) *tree.features = featuresAt(*hit, ray, si);
  const Vec3 d = normalize(ray.d);
  const Vec3 toEye = -d;
  const Vec3 n = faceForward(si.ns, toEye);  // shade the side the ray sees

  Rgb colour = localShading(si, m, n, toEye, sampler, counts);
  if (depth >= scene_.settings.maxDepth) return colour;

  const float cutoff = scene_.settings.minWeight;
  auto branch = [&](const Rgb& k, const Vec3& dir, uint64_t& counter) {
    const Rgb w = weight * k;
    if (maxComponent(w) < cutoff || maxComponent(w) <= 0) return;
    if (tree.budget <= 0) {
      tree.truncated = true;
      return;
    }
    --tree.budget;
    ++counter;
    colour += k * trace(spawnRay(si, dir), depth + 1, w, tree, sampler, counts);
  };
  // With roughness, each sample follows one direction of a Phong lobe about the ideal one
  // (Cook's glossy reflection and blurry refraction); a direction that would cross to the
  // wrong side of the surface keeps the ideal one.
  const Vec3 ng = faceForward(si.ng, toEye);
  auto blur = [&](const Vec3& ideal, bool below, float roughness) {
    if (roughness <= 0) return ideal;
    const Vec3 w = cosinePowerLobe(ideal, roughnessToExponent(roughness), sampler.get2D());
    return (dot(w, ng) < 0) == below ? w : ideal;
  };
  if (const Rgb kr = m.reflectAt(-dot(d, n)); maxComponent(kr) > 0)
    branch(kr, blur(reflect(d, n), false, m.roughness), counts.reflection);
  if (const float fc = m.coatFresnel(-dot(d, n)); fc > 0)
    branch(Rgb{fc}, blur(reflect(d, n), false, m.coat.roughness), counts.reflection);
  branch(m.transparency, d, counts.transparency);  // the view ray's extension, unbent
  if (maxComponent(m.transmit) > 0) {
    // Which medium the ray is in follows from the geometric normal's side.
    const bool entering = dot(d, si.ng) < 0;
    const float r = entering ? 1 / m.ior : m.ior;
    if (auto d2 = refract(d, n, r))
      branch(m.transmit, blur(normalize(*d2), true, m.roughness), counts.refraction);
    else
      branch(m.transmit, blur(reflect(d, n), false, m.roughness),
             counts.reflection);  // total internal reflection
  }
  return colour;
}

}  // namespace kousen
