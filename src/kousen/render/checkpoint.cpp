#include "kousen/render/checkpoint.h"

#include <fmt/format.h>

#include <cstring>
#include <fstream>

#include "kousen/scene/mesh_file.h"
#include "kousen/util/atomic_file.h"
#include "kousen/util/error.h"

namespace kousen {

namespace {

// The last character is the version of the sample sequence as well as of the layout: a film
// may only be continued by the same sampler (2: one 1D pair per two draws, 2026-12-13; 3: the
// film's layers, 2026-12-22).
constexpr char kMagic[8] = {'K', 'O', 'U', 'S', 'E', 'N', 'C', '3'};

struct Header {
  char magic[8];
  uint32_t width, height;
  uint64_t fingerprint;
  uint32_t layers, reserved;
};

}  // namespace

void writeCheckpoint(const std::filesystem::path& path, const Film& film, uint64_t fingerprint) {
  replaceAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    Header h{{}, uint32_t(film.width), uint32_t(film.height), fingerprint, film.layers, 0};
    std::memcpy(h.magic, kMagic, 8);
    out.write(reinterpret_cast<const char*>(&h), sizeof h);
    out.write(reinterpret_cast<const char*>(film.sum.data()),
              std::streamsize(film.sum.size() * sizeof(Rgb)));
    out.write(reinterpret_cast<const char*>(film.samples.data()),
              std::streamsize(film.samples.size() * sizeof(uint32_t)));
    out.write(reinterpret_cast<const char*>(film.extra.data()),
              std::streamsize(film.extra.size() * sizeof(float)));
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write checkpoint", path.string()));
  });
}

Film readCheckpoint(const std::filesystem::path& path, uint64_t fingerprint, int width, int height,
                    unsigned layers) {
  checkReadableFile(path, "checkpoint");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const uint64_t size = uint64_t(in.tellg());
  in.seekg(0);
  Header h{};
  in.read(reinterpret_cast<char*>(&h), sizeof h);
  if (in && std::memcmp(h.magic, kMagic, 7) == 0 && h.magic[7] != kMagic[7])
    throw InputError(fmt::format(
        "{}: this checkpoint was made by another version of Kousen, whose samples this one "
        "cannot continue; render again without resuming",
        path.string()));
  if (!in || std::memcmp(h.magic, kMagic, 8) != 0)
    throw InputError(fmt::format("{}: not a Kousen checkpoint", path.string()));
  if (h.fingerprint != fingerprint || int(h.width) != width || int(h.height) != height ||
      h.layers != layers)
    throw InputError(fmt::format(
        "{}: this checkpoint was made for another scene or other settings ({}x{}); resume with "
        "the same scene file and options",
        path.string(), h.width, h.height));
  Film film(width, height, layers);
  const uint64_t expected = sizeof h + film.sum.size() * (sizeof(Rgb) + sizeof(uint32_t)) +
                            film.extra.size() * sizeof(float);
  if (size != expected)
    throw InputError(fmt::format("{}: damaged checkpoint ({} bytes, expected {})", path.string(),
                                 size, expected));
  in.read(reinterpret_cast<char*>(film.sum.data()), std::streamsize(film.sum.size() * sizeof(Rgb)));
  in.read(reinterpret_cast<char*>(film.samples.data()),
          std::streamsize(film.samples.size() * sizeof(uint32_t)));
  in.read(reinterpret_cast<char*>(film.extra.data()),
          std::streamsize(film.extra.size() * sizeof(float)));
  if (!in) throw InputError(fmt::format("{}: damaged checkpoint", path.string()));
  return film;
}

}  // namespace kousen
