// Every input the fuzzers ever broke a reader with (tests/fuzz-regressions/), read again: each
// must now be accepted or refused with an InputError, promptly.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

#include "kousen/rays/ray_batch.h"
#include "kousen/scene/obj_reader.h"
#include "kousen/scene/ply_reader.h"
#include "kousen/scene/scene_loader.h"
#include "kousen/util/error.h"

namespace kousen {
namespace {

TEST(FuzzRegressions, EveryFoundInputIsHandled) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(KOUSEN_SOURCE_DIR "/tests/fuzz-regressions")) {
    const auto& path = entry.path();
    SCOPED_TRACE(path.string());
    const auto start = std::chrono::steady_clock::now();
    try {
      if (path.extension() == ".ply")
        readPly(path);
      else if (path.extension() == ".obj")
        readObj(path);
      else if (path.extension() == ".json" || path.extension() == ".pbrt" ||
               path.extension() == ".xml")
        loadScene(path, nullptr);
      else if (path.extension() == ".rays")
        readRays(path);
      else
        ADD_FAILURE() << "no reader for this extension";
    } catch (const InputError&) {
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
    ++count;
  }
  EXPECT_GE(count, 1);
}

}  // namespace
}  // namespace kousen
