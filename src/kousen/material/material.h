#pragma once

#include <memory>
#include <string>

#include "kousen/material/microfacet.h"
#include "kousen/material/optics.h"
#include "kousen/material/texture.h"
#include "kousen/math/rgb.h"
#include "kousen/math/vec.h"

namespace kousen {

// The Whitted/Phong material of the lecture. Every coefficient is an RGB weight.
struct Material {
  std::string name;
  Rgb ambient{0.0f};  // k_a, reflectance of the global ambient light (defaults to diffuse)
  Rgb diffuse{0.8f};  // k_d, Lambertian
  // When set, k_d varies over the surface (and k_a with it, unless given on its own).
  std::shared_ptr<const Texture> texture;
  bool ambientFollowsDiffuse = true;
  Rgb specular{0.0f};      // k_s, Phong highlight
  float shininess = 32;    // Phong exponent n
  Rgb reflect{0.0f};       // k_r, mirror reflection
  Rgb transmit{0.0f};      // k_t, refraction (bent by ior)
  Rgb transparency{0.0f};  // τ, see-through without bending (the lecture's "extension of the ray")
  float ior = 1;           // refractive index of the inside; the outside is vacuum (1)
  float roughness = 0;     // 0: perfect mirror and clear refraction; up to 1: glossy, blurry
  // The path tracer's microfacets for roughness (and the coat's): GGX's long tails or
  // Beckmann's Gaussian fall-off.
  Distribution distribution = Distribution::kGgx;
  // A metal: its mirror reflectance is the Fresnel term of the complex index η + ik instead of
  // the constant k_r.
  bool conductor = false;
  Rgb eta{0.0f}, k{0.0f};
  // A clear dielectric layer over the diffuse base (plastic, varnish): Fresnel reflection by
  // its own ior and roughness; what it lets through reaches the base and comes back out
  // through it. ior 0: no coat.
  struct Coat {
    float ior = 0, roughness = 0;
  } coat;
  bool coated() const { return coat.ior > 0; }
  // Reflectance of the coat at cosine cosI on the outside.
  float coatFresnel(float cosI) const {
    return coated() ? fresnelDielectric(cosI, 1 / coat.ior) : 0;
  }
  Rgb emission{0.0f};  // radiance emitted in every direction of its sides: an area light
  // Which side emits: the front is where the geometric normal points (outside a sphere, the
  // side a triangle's vertices run counter-clockwise on).
  enum class Sides { kFront, kBack, kBoth } emissionSides = Sides::kFront;

  // The radiance leaving a surface with geometric normal ng towards w.
  Rgb emitted(const Vec3& ng, const Vec3& w) const {
    const float side = dot(ng, w);
    const bool lit =
        emissionSides == Sides::kBoth || (emissionSides == Sides::kFront ? side > 0 : side < 0);
    return lit ? emission : Rgb{0.0f};
  }

  // k_r for light arriving at cosine cosI to the normal.
  Rgb reflectAt(float cosI) const {
    if (!conductor) return reflect;
    return {fresnelConductor(cosI, eta.r, k.r), fresnelConductor(cosI, eta.g, k.g),
            fresnelConductor(cosI, eta.b, k.b)};
  }
  bool usesUv() const { return texture != nullptr; }  // whether shading reads texture coordinates
  Rgb diffuseAt(const Vec2& uv) const { return texture ? texture->evaluate(uv) : diffuse; }
  Rgb ambientAt(const Vec2& uv) const {
    return texture && ambientFollowsDiffuse ? texture->evaluate(uv) : ambient;
  }

  // How much light a shadow ray keeps when it passes through this surface.
  Rgb shadowFilter() const { return min(transparency + transmit, Rgb{1.0f}); }
  bool isOpaqueToShadows() const { return maxComponent(shadowFilter()) <= 0; }
};

}  // namespace kousen
