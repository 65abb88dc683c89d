#include "kousen/scene/scene_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "kousen/scene/builder.h"
#include "kousen/scene/json_reader.h"
#include "kousen/scene/json_writer.h"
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
                        const Limits& limits, SceneFormat format) {
  // The importers resolve files against the folder of the scene's name.
  const SceneDescription d =
      format == SceneFormat::kPbrt      ? importPbrtText(text, baseDir / fileName, warnings)
      : format == SceneFormat::kMitsuba ? importMitsubaText(text, baseDir / fileName, warnings)
                                        : readSceneJson(text, fileName);
  return loadSceneFromDescription(d, baseDir, warnings, limits);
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

namespace {

// An imported scene with path overrides: through its JSON form, read back as a Kousen scene's
// (the same values: `kousen convert` is tested to render the same image), keeping its sources.
SceneDescription overridden(SceneDescription d, const std::vector<Override>& overrides,
                            const std::filesystem::path& file) {
  if (overrides.empty()) return d;
  nlohmann::json json = writeSceneJson(d);
  for (const Override& o : overrides) applyOverride(json, o, file.string());
  SceneDescription result = readSceneJson(json, file.string());
  result.sources = std::move(d.sources);
  return result;
}

}  // namespace

Scene loadScene(const std::filesystem::path& file, std::vector<std::string>* warnings,
                const Limits& limits, SceneFormat format, const std::vector<Override>& overrides) {
  const SceneFormat f = sceneFormatOf(file, format);
  if (f == SceneFormat::kPbrt || f == SceneFormat::kMitsuba) {
    std::map<std::string, std::string> parameters;
    std::vector<Override> paths;
    for (const Override& o : overrides)
      if (f == SceneFormat::kMitsuba && isParameterName(o.path))
        parameters[o.path] = o.value;
      else
        paths.push_back(o);
    SceneDescription d = f == SceneFormat::kPbrt ? importPbrt(file, warnings)
                                                 : importMitsuba(file, warnings, parameters);
    return loadSceneFromDescription(overridden(std::move(d), paths, file), file.parent_path(),
                                    warnings, limits);
  }
  checkReadableFile(file, "scene");
  std::ifstream in(file, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);  // a UTF-8 byte order mark
  nlohmann::json json = parseSceneJson(text, file.string());
  for (const Override& o : overrides) applyOverride(json, o, file.string());
  SceneDescription d = readSceneJson(json, file.string());
  d.sources.push_back(file);
  return loadSceneFromDescription(d, file.parent_path(), warnings, limits);
}

}  // namespace kousen
