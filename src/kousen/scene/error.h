#pragma once

#include <stdexcept>

namespace kousen {

// A problem with the user's input (scene file, mesh, command line): exit status 2. The message
// is complete and names the file and the place, ready to print as it is.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace kousen
