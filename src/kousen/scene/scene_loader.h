#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "kousen/scene/scene.h"

namespace kousen {

// Reads a Kousen JSON scene (docs/scene-format.md). Throws InputError with a message that names
// the file, the JSON path of the culprit and what is wrong. Non-fatal remarks (e.g. skipped
// degenerate triangles) go to `warnings`.
// Meshes are refused before they are read when their estimated memory (from their file sizes)
// would take the total past `memoryBudget` bytes.
Scene loadScene(const std::filesystem::path& file, std::vector<std::string>* warnings,
                uint64_t memoryBudget = UINT64_MAX);

// The same from text in memory; relative mesh paths resolve against `baseDir`.
Scene loadSceneFromText(const std::string& text, const std::string& fileName,
                        const std::filesystem::path& baseDir, std::vector<std::string>* warnings,
                        uint64_t memoryBudget = UINT64_MAX);

}  // namespace kousen
