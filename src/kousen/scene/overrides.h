#pragma once
// Scene values set from outside the file: `kousen render -D camera.fov=30 -D spp=64`.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace kousen {

// A JSON path (camera.fov, objects[2].material.roughness) or, for a Mitsuba scene, the name of
// one of its $parameters (spp), and the value as the user wrote it.
struct Override {
  std::string path, value;
};

// "PATH=VALUE" as an Override; InputError naming the argument when there is no '=' or no path.
Override parseOverride(const std::string& argument);

// Whether `path` is a single name (a Mitsuba $parameter, when the scene has one of that name)
// rather than a path into the scene.
bool isParameterName(const std::string& path);

// Sets o.path in `scene`, the JSON of a Kousen scene, to o.value read as JSON (text that is not
// JSON is a string: -D objects[0].material=red). Missing objects on the way are made; an index
// must name an element that is there; a step into a value that is not an object or array is
// refused. InputError names `fileName`, the -D and the step. The scene's reader then checks the
// result as it checks a file: an unknown key is refused with a suggestion.
void applyOverride(nlohmann::json& scene, const Override& o, const std::string& fileName);

}  // namespace kousen
