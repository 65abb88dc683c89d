#pragma once

#include <filesystem>
#include <stdexcept>

namespace kousen {

// A problem with the user's input (scene file, mesh, command line): exit status 2. The message
// is complete and names the file and the place, ready to print as it is.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The check every reader makes before opening a file: it exists, is readable, and is a regular
// file (not a folder, and not a device or pipe that could be endless or block). `what` names
// the kind of file in the message ("mesh", "scene", …).
void checkReadableFile(const std::filesystem::path& path, const char* what);

}  // namespace kousen
