#include "kousen/light/light.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace kousen {

LightSample PointLight::sample(const Vec3& p) const {
  const Vec3 toLight = position_ - p;
  const float d = length(toLight);
  const float falloff = attenuation_.x + attenuation_.y * d + attenuation_.z * d * d;
  return {toLight / d, position_, false, intensity_ / falloff};
}

SpotLight::SpotLight(const Vec3& position, const Vec3& direction, const Rgb& intensity,
                     const Vec3& attenuation, float innerDegrees, float outerDegrees)
    : point_(position, intensity, attenuation),
      axis_(normalize(direction)),
      cosInner_(std::cos(innerDegrees * std::numbers::pi_v<float> / 180)),
      cosOuter_(std::cos(outerDegrees * std::numbers::pi_v<float> / 180)) {}

LightSample SpotLight::sample(const Vec3& p) const {
  LightSample s = point_.sample(p);
  const float c = dot(-s.wi, axis_);  // the cosine of the angle off the axis
  const float t = cosInner_ > cosOuter_
                      ? std::clamp((c - cosOuter_) / (cosInner_ - cosOuter_), 0.0f, 1.0f)
                      : float(c >= cosOuter_);
  s.intensity = s.intensity * (t * t * (3 - 2 * t));
  return s;
}

}  // namespace kousen
