#pragma once

#include <algorithm>
#include <cmath>
#include <optional>

#include "kousen/math/vec.h"

namespace kousen {

// The lecture's refraction: D2 = r·D + (w − k)·N with r = n1/n2, w = −(D·N)·r and
// k = √(1 + (w − r)(w + r)); D and N unit, N facing the incoming ray (D·N ≤ 0). Nothing when
// the root is imaginary: total internal reflection.
inline std::optional<Vec3> refract(const Vec3& D, const Vec3& N, float r) {
  const float w = -dot(D, N) * r;
  const float k2 = 1 + (w - r) * (w + r);
  if (k2 < 0) return std::nullopt;
  return r * D + (w - std::sqrt(k2)) * N;
}

// Fresnel reflectance of unpolarized light at a smooth dielectric boundary; `r` = n1/n2 and
// cosI the cosine on the incoming side. 1 under total internal reflection.
inline float fresnelDielectric(float cosI, float r) {
  const float sin2T = r * r * (1 - cosI * cosI);
  if (sin2T >= 1) return 1;
  const float cosT = std::sqrt(1 - sin2T);
  const float rs = (r * cosI - cosT) / (r * cosI + cosT);
  const float rp = (cosI - r * cosT) / (cosI + r * cosT);
  return 0.5f * (rs * rs + rp * rp);
}

// Fresnel reflectance of a conductor with complex refractive index η + ik (per channel) for
// unpolarized light arriving at cosine cosI, from vacuum: the exact formula (as in pbrt).
inline float fresnelConductor(float cosI, float eta, float k) {
  cosI = std::clamp(cosI, 0.0f, 1.0f);
  const float c2 = cosI * cosI, s2 = 1 - c2;
  const float t0 = eta * eta - k * k - s2;
  const float a2b2 = std::sqrt(std::max(0.0f, t0 * t0 + 4 * eta * eta * k * k));
  const float a = std::sqrt(std::max(0.0f, 0.5f * (a2b2 + t0)));
  const float t1 = a2b2 + c2, t2 = 2 * cosI * a;
  const float rs = (t1 - t2) / (t1 + t2);
  const float t3 = c2 * a2b2 + s2 * s2, t4 = t2 * s2;
  const float rp = rs * (t3 - t4) / (t3 + t4);
  return 0.5f * (rs + rp);
}

}  // namespace kousen
