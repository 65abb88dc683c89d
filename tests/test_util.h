#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "kousen/render/renderer.h"
#include "kousen/render/whitted.h"
#include "kousen/scene/scene_loader.h"

namespace kousen::test {

// Writes `bytes` to a file `name` in a scratch folder of the given test suite's own.
inline std::filesystem::path writeTemp(const std::string& suite, const std::string& name,
                                       const std::string& bytes) {
  const auto dir = std::filesystem::temp_directory_path() / ("kousen-" + suite);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
  return dir / name;
}

inline Scene sceneFromJson(const std::string& json) {
  return loadSceneFromText(json, "test.json", KOUSEN_SOURCE_DIR, nullptr);
}

// Renders the scene with its own settings through `integrator`.
inline RenderResult renderWith(const Scene& scene, const Integrator& integrator, int threads = 1) {
  const RenderSettings& s = scene.settings;
  return render(scene.camera.make(s.width, s.height), integrator,
                {.width = s.width,
                 .height = s.height,
                 .spp = s.spp,
                 .seed = s.seed,
                 .threads = threads,
                 .filter = s.filter,
                 .motionBlur = scene.hasMotion});
}

inline RenderResult renderWhitted(const Scene& scene, int threads = 1) {
  return renderWith(scene, WhittedIntegrator(scene), threads);
}

}  // namespace kousen::test
