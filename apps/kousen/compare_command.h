#pragma once

#include <string>

namespace kousen {

struct CompareOptions {
  std::string image, reference;
};

// `kousen compare`: reads two images (PNG, EXR, PFM) and prints one JSON line with their RMSE,
// largest difference and counts of differing and non-finite pixels. Returns the exit status.
int runCompare(const CompareOptions& options);

}  // namespace kousen
