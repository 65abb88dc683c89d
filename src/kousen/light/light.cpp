#include "kousen/light/light.h"

namespace kousen {

LightSample PointLight::sample(const Vec3& p) const {
  const Vec3 toLight = position_ - p;
  const float d = length(toLight);
  const float falloff = attenuation_.x + attenuation_.y * d + attenuation_.z * d * d;
  return {toLight / d, position_, false, intensity_ / falloff};
}

}  // namespace kousen
