#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "kousen/scene/description.h"

namespace kousen {

// Reads a pbrt-v4 scene file (the subset listed in docs/import.md) as the equivalent Kousen
// scene description (docs/scene-format.md), each part's Origin its file and line: the camera, film,
// sampler and integrator settings, named and inline materials, textures, shapes (meshes inline, in
// world space; PLY files by reference), lights and object instances. File paths in the result are
// relative to the pbrt file's folder. Constructs outside the subset are stood in for as documented,
// each with one warning naming it and its line; what cannot be stood in for (a missing mesh file, a
// syntax error) throws InputError naming the file and line.
SceneDescription importPbrt(const std::filesystem::path& file, std::vector<std::string>* warnings);

// The same from text in memory: `name` names it in messages, and its folder is where the files
// the text names are found.
SceneDescription importPbrtText(const std::string& text, const std::filesystem::path& name,
                                std::vector<std::string>* warnings);

}  // namespace kousen
