#include "merge_command.h"

#include <fmt/format.h>

#include <map>

#include "exit_status.h"
#include "kousen/image/image_io.h"
#include "kousen/render/film_layers.h"
#include "kousen/render/part_file.h"
#include "kousen/util/error.h"
#include "render_output.h"

namespace kousen {

int runMerge(const MergeOptions& o) {
  return withExitStatus([&] {
    const ImageFormat format = imageFormatFor(o.output);  // refused before reading the parts
    std::vector<PartHeader> headers;
    for (const std::string& p : o.parts) headers.push_back(readPart(p));
    const PartHeader& first = headers[0];
    std::map<int, std::string> seen;
    for (size_t k = 0; k < headers.size(); ++k) {
      const PartHeader& h = headers[k];
      if (h.fingerprint != first.fingerprint || h.width != first.width ||
          h.height != first.height || h.spp != first.spp || h.aov != first.aov ||
          h.tiles.parts != first.tiles.parts || h.layers != first.layers ||
          h.noiseThreshold != first.noiseThreshold || h.minSpp != first.minSpp ||
          h.outputLayers != first.outputLayers)
        throw InputError(fmt::format(
            "{}: belongs to another render than {} (another scene, scene file contents, options "
            "or number of parts)",
            o.parts[k], o.parts[0]));
      const auto [it, added] = seen.emplace(h.tiles.part, o.parts[k]);
      if (!added)
        throw InputError(fmt::format("{} and {} are both part {} of {}", it->second, o.parts[k],
                                     h.tiles.part + 1, h.tiles.parts));
    }
    std::string missing;
    for (int part = 0; part < first.tiles.parts; ++part)
      if (!seen.count(part)) missing += fmt::format("{}{}", missing.empty() ? "" : ", ", part + 1);
    const bool several = missing.find(',') != std::string::npos;
    if (!missing.empty())
      throw InputError(fmt::format("part{} {} of {} {} missing: every part is needed",
                                   several ? "s" : "", missing, first.tiles.parts,
                                   several ? "are" : "is"));
    Film film(first.width, first.height, first.layers);
    for (const std::string& p : o.parts) readPart(p, &film);
    // The layers the parts were asked for, as one process writes them.
    const std::vector<Layer> layers = layersOf(first.outputLayers);
    if (!layers.empty() && format != ImageFormat::kExr)
      throw InputError(fmt::format(
          "{}: the parts were rendered with --layers, which go into one multi-layer EXR file: "
          "name the output .exr",
          o.output));
    if (!layers.empty())
      writeLayeredExr(layeredImage(film.resolve(), film, layers, 0, 0, film.width, film.height),
                      o.output);
    else
      writeRenderedImage(film.resolve(), o.output,
                         first.aov ? std::optional(Aov(first.aov - 1)) : std::nullopt);
    return 0;
  });
}

}  // namespace kousen
