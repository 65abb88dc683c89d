#pragma once

#include <cstdio>
#include <exception>

#include "kousen/util/error.h"

namespace kousen {

// Runs a command's body and maps what escapes it to the documented exit status: 2 for bad
// input (the message already names the file and place), 1 for anything else.
template <class F>
int withExitStatus(F&& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "kousen: error: %s\n", printable(e.what()).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kousen: error: %s\n", printable(e.what()).c_str());
    return 1;
  }
}

}  // namespace kousen
