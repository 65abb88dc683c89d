#pragma once

#include <cstdio>
#include <exception>
#include <string>
#include <utility>

#include "kousen/util/error.h"

namespace kousen {

// Runs a command's body and maps what escapes it to the documented exit status: 2 for bad
// input (the message already names the file and place), 1 for anything else.
// `who` goes before the message (the rank of an MPI render).
template <class F>
int withExitStatus(const std::string& who, F&& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "kousen: %serror: %s\n", who.c_str(), printable(e.what()).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kousen: %serror: %s\n", who.c_str(), printable(e.what()).c_str());
    return 1;
  }
}

template <class F>
int withExitStatus(F&& body) {
  return withExitStatus(std::string(), std::forward<F>(body));
}

}  // namespace kousen
