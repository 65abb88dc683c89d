#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "kousen/render/path.h"
#include "kousen/render/renderer.h"
#include "kousen/render/whitted.h"
#include "kousen/scene/scene_loader.h"

namespace kousen::test {

// A scratch folder of the given test suite's own, and of this process's: ctest runs tests in
// parallel processes, which must not overwrite each other's files of the same name.
inline std::filesystem::path tempDir(const std::string& suite) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("kousen-" + suite + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// Writes `bytes` to a file `name` in the suite's scratch folder.
inline std::filesystem::path writeTemp(const std::string& suite, const std::string& name,
                                       const std::string& bytes) {
  const auto path = tempDir(suite) / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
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

// An imported scene (JSON from an importer, read from `file`) rendered tiny (24², 2 spp) by the
// path tracer: every pixel finite, something lit.
inline void expectRendersLit(nlohmann::json scene, const std::filesystem::path& file) {
  scene["image"]["width"] = 24, scene["image"]["height"] = 24, scene["image"]["spp"] = 2;
  std::vector<std::string> warnings;
  const Scene s = loadSceneFromJson(scene, file.string(), file.parent_path(), &warnings);
  const Image img = renderWith(s, PathIntegrator(s), 2).image;
  double sum = 0;
  for (const Rgb& p : img.pixels) {
    ASSERT_TRUE(isFinite(p));
    sum += luminance(p);
  }
  EXPECT_GT(sum, 0);
}

}  // namespace kousen::test
