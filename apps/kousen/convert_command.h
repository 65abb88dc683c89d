#pragma once

#include <string>

namespace kousen {

struct ConvertOptions {
  std::string scene, output;
  std::string format = "auto";
};

// `kousen convert`: imports a pbrt-v4 or Mitsuba 3 scene and writes it as a Kousen JSON scene, its
// file paths made relative to the output's folder; warnings (stand-ins) go to stderr. Returns the
// exit status.
int runConvert(const ConvertOptions& options);

}  // namespace kousen
