#pragma once
// Kousen JSON (docs/scene-format.md) into a SceneDescription. The reader checks what JSON can
// get wrong (syntax, types, unknown keys and names, each with its file and JSON path); the
// ranges and the relations between values are validate()'s.

#include <nlohmann/json.hpp>
#include <string>

#include "kousen/scene/description.h"

namespace kousen {

// Throws InputError "file:line:column: JSON syntax error: ..." for text that is not JSON.
SceneDescription readSceneJson(const std::string& text, const std::string& fileName);
// The text as JSON; a syntax error is an InputError with the file, line and column.
nlohmann::json parseSceneJson(const std::string& text, const std::string& fileName);
SceneDescription readSceneJson(const nlohmann::json& json, const std::string& fileName);

}  // namespace kousen
