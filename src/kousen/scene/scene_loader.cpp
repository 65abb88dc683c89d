#include "kousen/scene/scene_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "kousen/scene/builder.h"
#include "kousen/scene/json_reader.h"
#include "kousen/scene/mitsuba_import.h"
#include "kousen/scene/pbrt_import.h"
#include "kousen/scene/validate.h"
#include "kousen/util/error.h"

namespace kousen {

Scene loadSceneFromDescription(const SceneDescription& d, const std::filesystem::path& baseDir,
                               std::vector<std::string>* warnings, const Limits& limits) {
  validate(d, limits);
  return buildScene(d, baseDir, warnings, limits);
}

Scene loadSceneFromText(const std::string& text, const std::string& fileName,
                        const std::filesystem::path& baseDir, std::vector<std::string>* warnings,
                        const Limits& limits) {
  return loadSceneFromDescription(readSceneJson(text, fileName), baseDir, warnings, limits);
}

Scene loadSceneFromJson(const nlohmann::json& json, const std::string& fileName,
                        const std::filesystem::path& baseDir, std::vector<std::string>* warnings,
                        const Limits& limits) {
  return loadSceneFromDescription(readSceneJson(json, fileName), baseDir, warnings, limits);
}

SceneFormat sceneFormatNamed(const std::string& name) {
  if (const auto format = valueNamed<SceneFormat>(name)) return *format;
  throw InputError(unknownNameMessage(Names<SceneFormat>::kWhat, name, namesOf<SceneFormat>()));
}

SceneFormat sceneFormatOf(const std::filesystem::path& file, SceneFormat requested) {
  if (requested != SceneFormat::kAuto) return requested;
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".pbrt") return SceneFormat::kPbrt;
  if (ext == ".xml") return SceneFormat::kMitsuba;
  return SceneFormat::kKousen;
}

Scene loadScene(const std::filesystem::path& file, std::vector<std::string>* warnings,
                const Limits& limits, SceneFormat format) {
  switch (sceneFormatOf(file, format)) {
    case SceneFormat::kPbrt:
      return loadSceneFromDescription(importPbrt(file, warnings), file.parent_path(), warnings,
                                      limits);
    case SceneFormat::kMitsuba:
      return loadSceneFromDescription(importMitsuba(file, warnings), file.parent_path(), warnings,
                                      limits);
    default:
      break;
  }
  checkReadableFile(file, "scene");
  std::ifstream in(file, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);  // a UTF-8 byte order mark
  SceneDescription d = readSceneJson(text, file.string());
  d.sources.push_back(file);
  return loadSceneFromDescription(d, file.parent_path(), warnings, limits);
}

}  // namespace kousen
