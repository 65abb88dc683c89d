#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "kousen/scene/description.h"

namespace kousen {

// Reads a Mitsuba 3 XML scene (its scalar_rgb view; the subset listed in docs/import.md) as the
// equivalent Kousen scene description, as importPbrt does for pbrt-v4 (each part's Origin its
// file and line): defaults and $-parameters,
// include, sensor, film, sampler, integrator, BSDFs (by id or inline), shapes, emitters. File
// paths in the result are relative to the XML file's folder. Unsupported constructs stand in
// with one warning each naming the element and line; what cannot stand in (malformed XML, a
// missing mesh, an undefined reference) throws InputError naming the file and line.
// `parameters` replace the defaults of $parameters (kousen render -D spp=64); one the scene does
// not declare is an InputError naming it, with the scene's parameters.
SceneDescription importMitsuba(const std::filesystem::path& file,
                               std::vector<std::string>* warnings,
                               const std::map<std::string, std::string>& parameters = {});

// The same from text in memory: `name` names it in messages, and its folder is where the files
// the text names are found.
SceneDescription importMitsubaText(const std::string& text, const std::filesystem::path& name,
                                   std::vector<std::string>* warnings);

}  // namespace kousen
