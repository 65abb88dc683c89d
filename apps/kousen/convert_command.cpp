#include "convert_command.h"

#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "exit_status.h"
#include "kousen/scene/json_writer.h"
#include "kousen/scene/mitsuba_import.h"
#include "kousen/scene/pbrt_import.h"
#include "kousen/scene/scene_loader.h"
#include "kousen/scene/validate.h"
#include "kousen/util/atomic_file.h"

namespace kousen {

namespace {

namespace fs = std::filesystem;

// Every "file" names a path relative to the scene it came from: re-anchor it at `to`.
void reanchorFiles(nlohmann::ordered_json& j, const fs::path& from, const fs::path& to) {
  if (j.is_object()) {
    for (auto& [key, value] : j.items()) {
      if (key == "file" && value.is_string())
        value = (from / value.get<std::string>())
                    .lexically_normal()
                    .lexically_relative(to)
                    .generic_string();
      else
        reanchorFiles(value, from, to);
    }
  } else if (j.is_array()) {
    for (auto& value : j) reanchorFiles(value, from, to);
  }
}

}  // namespace

int runConvert(const ConvertOptions& o) {
  return withExitStatus([&] {
    const fs::path in(o.scene), out(o.output);
    const SceneFormat format = sceneFormatOf(in, sceneFormatNamed(o.format));
    if (format != SceneFormat::kPbrt && format != SceneFormat::kMitsuba)
      throw InputError(o.scene + ": convert reads pbrt-v4 (.pbrt) and Mitsuba 3 (.xml) scenes");
    std::vector<std::string> warnings;
    const SceneDescription description =
        format == SceneFormat::kPbrt ? importPbrt(in, &warnings) : importMitsuba(in, &warnings);
    // A scene that could never render is refused; the render limits are the renderer's.
    Limits unlimited;
    unlimited.resolution = unlimited.spp = unlimited.depth = std::numeric_limits<int>::max();
    validate(description, unlimited);
    for (const auto& w : warnings)
      std::fprintf(stderr, "kousen: warning: %s\n", printable(w).c_str());
    nlohmann::ordered_json scene = writeSceneJson(description);
    reanchorFiles(scene, fs::absolute(in).parent_path(), fs::absolute(out).parent_path());
    writeTextAtomically(out, scene.dump(1) + "\n");
    return 0;
  });
}

}  // namespace kousen
