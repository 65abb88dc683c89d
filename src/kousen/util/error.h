#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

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

// The message with control characters and bytes that are not UTF-8 written as \xNN: messages
// quote the input, and a binary file's bytes must not reach the terminal raw.
std::string printable(std::string_view message);

}  // namespace kousen
