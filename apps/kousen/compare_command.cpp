#include "compare_command.h"

#include <fmt/format.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "exit_status.h"
#include "kousen/image/compare.h"
#include "kousen/image/image_io.h"

namespace kousen {

int runCompare(const CompareOptions& o) {
  return withExitStatus([&] {
    const Image image = readImage(o.image), reference = readImage(o.reference);
    if (image.width != reference.width || image.height != reference.height)
      throw InputError(fmt::format("{} is {}x{} but {} is {}x{}", o.image, image.width,
                                   image.height, o.reference, reference.width, reference.height));
    const ImageDifference d = compareImages(image, reference);
    const nlohmann::json line = {{"rmse", d.rmse},
                                 {"max_abs", d.maxAbs},
                                 {"differing_pixels", d.differingPixels},
                                 {"non_finite_pixels", d.nonFinite},
                                 {"pixels", image.pixels.size()}};
    std::printf("%s\n", line.dump().c_str());
    return 0;
  });
}

}  // namespace kousen
