#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kousen/scene/description.h"
#include "kousen/scene/limits.h"
#include "kousen/scene/overrides.h"
#include "kousen/scene/scene.h"

namespace kousen {

// Reads a Kousen JSON scene (docs/scene-format.md). Throws InputError with a message that names
// the file, the JSON path of the culprit and what is wrong. Non-fatal remarks (e.g. skipped
// degenerate triangles) go to `warnings`.
// Settings past `limits` are refused with a hint how to raise the limit; meshes are refused
// before they are read when their estimated memory (from their file sizes) would take the total
// past `limits.memoryBytes`.
// Scene files are Kousen JSON, or pbrt-v4 and Mitsuba 3 scenes imported by scene/pbrt_import.h
// and scene/mitsuba_import.h; kAuto goes by the extension (.pbrt: pbrt, .xml: Mitsuba, anything
// else: Kousen).
enum class SceneFormat { kAuto, kKousen, kPbrt, kMitsuba };
template <>
struct Names<SceneFormat> {
  static constexpr std::string_view kWhat = "scene format";
  static constexpr std::array<std::pair<std::string_view, SceneFormat>, 4> kAll{
      {{"auto", SceneFormat::kAuto},
       {"kousen", SceneFormat::kKousen},
       {"pbrt", SceneFormat::kPbrt},
       {"mitsuba", SceneFormat::kMitsuba}}};
};
SceneFormat sceneFormatOf(const std::filesystem::path& file, SceneFormat requested);
// "auto", "kousen", "pbrt" or "mitsuba" (the --format option); InputError for anything else.
SceneFormat sceneFormatNamed(const std::string& name);

// `overrides` (kousen render -D) set values by their JSON path, in a Kousen scene's JSON or in
// the JSON form of an imported one (docs/scene-format.md); a single name that is one of a
// Mitsuba scene's $parameters sets that parameter.
Scene loadScene(const std::filesystem::path& file, std::vector<std::string>* warnings,
                const Limits& limits = {}, SceneFormat format = SceneFormat::kAuto,
                const std::vector<Override>& overrides = {});

// The same from text in memory (Kousen JSON, or pbrt or Mitsuba with `format`); relative file
// paths resolve against `baseDir`.
Scene loadSceneFromText(const std::string& text, const std::string& fileName,
                        const std::filesystem::path& baseDir, std::vector<std::string>* warnings,
                        const Limits& limits = {}, SceneFormat format = SceneFormat::kKousen);

// The same from parsed JSON: `fileName` names it in messages.
Scene loadSceneFromJson(const nlohmann::json& json, const std::string& fileName,
                        const std::filesystem::path& baseDir, std::vector<std::string>* warnings,
                        const Limits& limits = {});

// A description filled by any reader: validated, then built.
Scene loadSceneFromDescription(const SceneDescription& description,
                               const std::filesystem::path& baseDir,
                               std::vector<std::string>* warnings, const Limits& limits = {});

}  // namespace kousen
