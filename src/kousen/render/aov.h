#pragma once

#include <optional>
#include <string>

#include "kousen/math/rgb.h"
#include "kousen/render/integrator.h"
#include "kousen/scene/scene.h"
#include "kousen/util/names.h"

namespace kousen {

// Arbitrary output variables: what the camera ray sees, other than colour.
enum class Aov { kHitmask, kDepth, kNormal, kUv, kAlbedo };
template <>
struct Names<Aov> {
  static constexpr std::string_view kWhat = "AOV";
  static constexpr std::array<std::pair<std::string_view, Aov>, 5> kAll{{{"hitmask", Aov::kHitmask},
                                                                         {"depth", Aov::kDepth},
                                                                         {"normal", Aov::kNormal},
                                                                         {"uv", Aov::kUv},
                                                                         {"albedo", Aov::kAlbedo}}};
};

// Whether the values are data (written to 8-bit images without the sRGB curve) or colours.
bool aovIsData(Aov aov);

class AovIntegrator final : public Integrator {
 public:
  AovIntegrator(const Scene& scene, Aov aov) : scene_(scene), aov_(aov) {}
  // hitmask: (1,0,0) where the ray hits, else 0 (the lecture's first picture); depth: distance
  // from the eye (in every channel); normal: the unit shading normal; uv: (u, v, 0); albedo:
  // the diffuse colour. Misses give 0.
  Rgb li(const Ray& cameraRay, Sampler& sampler, RayCounts& counts,
         Features* features) const override;

 private:
  const Scene& scene_;
  Aov aov_;
};

}  // namespace kousen
