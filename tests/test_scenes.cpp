// Every example scene shipped under scenes/ loads and renders (small, one sample).

#include <gtest/gtest.h>

#include <filesystem>

#include "kousen/render/path.h"
#include "test_util.h"

namespace kousen {
namespace {

namespace fs = std::filesystem;

TEST(ExampleScenes, EverySceneLoadsAndRendersWithoutWarnings) {
  int count = 0;
  for (const auto& entry : fs::recursive_directory_iterator(KOUSEN_SOURCE_DIR "/scenes")) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().string());
    std::vector<std::string> warnings;
    Scene scene = loadScene(entry.path(), &warnings);
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    scene.settings.width = 32;
    scene.settings.height = 24;
    scene.settings.spp = 1;
    // With the scene's own integrator (a path-traced scene needs a few samples to show light).
    const bool path = scene.settings.integrator == IntegratorKind::kPath;
    if (path) scene.settings.spp = 4;
    const RenderResult r =
        path ? test::renderWith(scene, PathIntegrator(scene), 2) : test::renderWhitted(scene, 2);
    size_t lit = 0;
    for (const Rgb& p : r.image.pixels) {
      ASSERT_TRUE(isFinite(p));
      lit += maxComponent(p) > 0;
    }
    EXPECT_GT(lit, 0u) << "an all-black picture";
    ++count;
  }
  EXPECT_GE(count, 14);
}

}  // namespace
}  // namespace kousen
