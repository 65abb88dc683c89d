#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace kousen {

// Reads a pbrt-v4 scene file (the subset listed in docs/import.md) as the equivalent Kousen
// JSON scene (docs/scene-format.md): the camera, film, sampler and integrator settings, named
// and inline materials, textures, shapes (meshes inline, in world space; PLY files by
// reference), lights and object instances. File paths in the result are relative to the pbrt
// file's folder. Constructs outside the subset are stood in for as documented, each with one
// warning naming it and its line; what cannot be stood in for (a missing mesh file, a syntax
// error) throws InputError naming the file and line.
nlohmann::json importPbrt(const std::filesystem::path& file, std::vector<std::string>* warnings);

}  // namespace kousen
