#pragma once
// A SceneDescription as Kousen JSON: keys in the order the description lists them, values as
// they were written (a grey as one number, a filter by its name), numbers in the shortest form
// that reads back to the same float. Reading what this writes gives the description back.

#include <nlohmann/json.hpp>

#include "kousen/scene/description.h"

namespace kousen {

nlohmann::ordered_json writeSceneJson(const SceneDescription& scene);

}  // namespace kousen
