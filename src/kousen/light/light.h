#pragma once

#include "kousen/math/rgb.h"
#include "kousen/math/vec.h"

namespace kousen {

// What a light delivers to a point: the unit direction towards it, how far it is, and the
// incident intensity (before shadowing).
struct LightSample {
  Vec3 wi;
  Vec3 position;    // the light's position; meaningless when atInfinity
  bool atInfinity;  // directional lights: shadow rays are unbounded
  Rgb intensity;
};

class Light {
 public:
  virtual ~Light() = default;
  virtual LightSample sample(const Vec3& p) const = 0;
};

// A point light. Intensity falls off as 1 / (c + l·d + q·d²); the default (1, 0, 0) is the
// classic Whitted light with no falloff; (0, 0, 1) is the physical inverse square law.
class PointLight final : public Light {
 public:
  PointLight(const Vec3& position, const Rgb& intensity, const Vec3& attenuation)
      : position_(position), intensity_(intensity), attenuation_(attenuation) {}
  LightSample sample(const Vec3& p) const override;

 private:
  Vec3 position_;
  Rgb intensity_;
  Vec3 attenuation_;
};

// A point light shining into a cone about `direction`: full intensity within `inner` degrees
// of the axis, none beyond `outer`, a smoothstep of the angle's cosine in between.
class SpotLight final : public Light {
 public:
  SpotLight(const Vec3& position, const Vec3& direction, const Rgb& intensity,
            const Vec3& attenuation, float innerDegrees, float outerDegrees);
  LightSample sample(const Vec3& p) const override;

 private:
  PointLight point_;
  Vec3 axis_;
  float cosInner_, cosOuter_;
};

// Parallel light travelling along `direction` (as from the sun).
class DirectionalLight final : public Light {
 public:
  DirectionalLight(const Vec3& direction, const Rgb& intensity)
      : towardsLight_(-normalize(direction)), intensity_(intensity) {}
  LightSample sample(const Vec3&) const override {
    return {towardsLight_, Vec3{}, true, intensity_};
  }

 private:
  Vec3 towardsLight_;
  Rgb intensity_;
};

}  // namespace kousen
