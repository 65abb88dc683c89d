#pragma once

#include <atomic>
#include <cstdint>

#include "kousen/camera/camera.h"
#include "kousen/image/image.h"
#include "kousen/render/integrator.h"

namespace kousen {

struct RenderJob {
  int width, height, spp;
  uint64_t seed = 0;
  int threads = 0;  // 0: all hardware threads
};

// Shared with a reporter thread: how many pixels are finished.
struct RenderProgress {
  std::atomic<uint64_t> pixelsDone{0};
};

struct RenderResult {
  Image image;
  RayCounts rays;
};

// Renders in 16×16 tiles, in parallel. Each pixel is the mean of `spp` samples placed by
// pixelSample(); the image depends only on the job and the scene, not on the thread count.
RenderResult render(const Camera& camera, const Integrator& integrator, const RenderJob& job,
                    RenderProgress* progress = nullptr);

}  // namespace kousen
