#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace kousen {

// Reads a Mitsuba 3 XML scene (its scalar_rgb view; the subset listed in docs/import.md) as the
// equivalent Kousen JSON scene, as importPbrt does for pbrt-v4: defaults and $-parameters,
// include, sensor, film, sampler, integrator, BSDFs (by id or inline), shapes, emitters. File
// paths in the result are relative to the XML file's folder. Unsupported constructs stand in
// with one warning each naming the element and line; what cannot stand in (malformed XML, a
// missing mesh, an undefined reference) throws InputError naming the file and line.
nlohmann::json importMitsuba(const std::filesystem::path& file, std::vector<std::string>* warnings);

}  // namespace kousen
