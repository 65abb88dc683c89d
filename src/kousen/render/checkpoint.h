#pragma once

#include <cstdint>
#include <filesystem>

#include "kousen/render/film.h"

namespace kousen {

// A film saved mid-render, with a fingerprint of what was being rendered (scene file contents
// and every setting that changes the image), so that a render resumes only from its own
// checkpoint. Written atomically.
void writeCheckpoint(const std::filesystem::path& path, const Film& film, uint64_t fingerprint);

// Throws InputError when the file is not a checkpoint, is damaged, or was made for another
// fingerprint, image size or film layers.
Film readCheckpoint(const std::filesystem::path& path, uint64_t fingerprint, int width, int height,
                    unsigned layers = 0);

}  // namespace kousen
