#pragma once

#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kousen/accel/aggregate.h"
#include "kousen/camera/camera.h"
#include "kousen/light/environment.h"
#include "kousen/light/light.h"
#include "kousen/material/material.h"
#include "kousen/math/rgb.h"
#include "kousen/sampling/filter.h"

namespace kousen {

// The camera as the scene file states it; the Camera proper needs the final image size.
struct CameraSpec {
  Vec3 eye{0, 0, 0}, view{0, 0, -1}, up{0, 1, 0};
  std::optional<float> fovDegrees;     // vertical field of view
  std::optional<ScreenWindow> screen;  // the lecture's explicit window (wins over fov)
  Lens lens;

  Camera make(int width, int height) const;
};

enum class IntegratorKind { kWhitted, kPath };
enum class AcceleratorKind { kBvh, kLinear };

struct RenderSettings {
  int width = 640, height = 480, spp = 1;
  int maxDepth = 8;
  float minWeight = 1e-3f;  // ray-tree branches weighing less are not traced
  IntegratorKind integrator = IntegratorKind::kWhitted;
  AcceleratorKind accelerator = AcceleratorKind::kBvh;
  uint64_t seed = 0;
  PixelFilter filter;
  // Secondary rays one Whitted camera ray may spawn: weights of 1 (perfect glass that also
  // mirrors) never fall below min_weight, and such a tree doubles at every level; this keeps a
  // deep max_depth from hanging the render. Reaching it is counted and reported.
  int rayTreeBudget = 1 << 14;
};

struct Scene {
  CameraSpec camera;
  RenderSettings settings;
  Rgb background{0.0f};
  // When set, what rays that escape see instead of `background` (and light for the path tracer).
  std::unique_ptr<EnvironmentMap> environment;
  Rgb escaped(const Vec3& direction) const {
    return environment ? environment->radiance(direction) : background;
  }
  Rgb ambient{0.0f};
  std::vector<std::unique_ptr<Material>> materials;
  std::vector<std::unique_ptr<Light>> lights;
  std::vector<std::unique_ptr<Shape>> shapes;
  std::deque<std::vector<const Material*>> partMaterials;  // for meshes whose faces differ
  std::unique_ptr<Aggregate> aggregate;
  // What the loaded geometry was estimated to need, from its files' sizes.
  uint64_t geometryBytesEstimate = 0;
  // Whether some material lets shadow rays through (they then need the closest-hit walk).
  bool hasShadowFilters = false;
  // Whether something moves during the shutter (rays then get random times: motion blur).
  bool hasMotion = false;
  // Every file the image depends on, in the order read: the scene file and its includes, meshes
  // (with their MTL and buffers), textures and environment maps. A checkpoint's fingerprint
  // hashes them.
  std::vector<std::filesystem::path> inputFiles;
};

}  // namespace kousen
