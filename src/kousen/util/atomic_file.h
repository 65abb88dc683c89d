#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace kousen {

// Produces `path` all at once: `write` fills a temporary file in the same folder, which is then
// renamed over `path` (atomic on POSIX). On failure the temporary is removed, `path` is left
// as it was, and the exception goes on. A symbolic link is followed (its target is replaced,
// the link stays); a path that is there but is not a regular file (/dev/null, a pipe) is
// written to directly, never replaced.
void replaceAtomically(const std::filesystem::path& path,
                       const std::function<void(const std::filesystem::path& tmp)>& write);

void writeTextAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace kousen
