#pragma once

#include <string>
#include <vector>

namespace kousen {

struct MergeOptions {
  std::vector<std::string> parts;
  std::string output;
};

// `kousen merge part-*.kpart -o out.exr`: checks that the parts are of one render (the same
// scene files, options and size) and cover every pixel exactly once, then writes the image —
// the one a single process renders, bit for bit. Returns the exit status (2 naming a missing,
// duplicated, foreign, damaged or unfinished part).
int runMerge(const MergeOptions& options);

}  // namespace kousen
