// Every example scene shipped under scenes/ loads and renders (small, one sample).

#include <gtest/gtest.h>

#include <filesystem>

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
    const RenderResult r = test::renderWhitted(scene, 2);
    size_t lit = 0;
    for (const Rgb& p : r.image.pixels) {
      ASSERT_TRUE(isFinite(p));
      lit += maxComponent(p) > 0;
    }
    EXPECT_GT(lit, 0u) << "an all-black picture";
    ++count;
  }
  EXPECT_GE(count, 9);
}

}  // namespace
}  // namespace kousen
