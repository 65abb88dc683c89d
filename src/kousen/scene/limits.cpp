#include "kousen/scene/limits.h"

#include <fmt/format.h>

#include <charconv>
#include <vector>

#include "kousen/util/error.h"
#include "kousen/util/names.h"

namespace kousen {

void Limits::set(std::string_view assignment) {
  const size_t eq = assignment.find('=');
  const std::string_view name = assignment.substr(0, eq);
  struct Entry {
    std::string_view name;
    int* value;
    int64_t max;  // past these even a patient user gets integer overflow, not a picture
  };
  const Entry entries[] = {{"resolution", &resolution, 1 << 20},
                           {"spp", &spp, 1 << 30},
                           {"depth", &depth, 1 << 20},
                           {"ray-tree", &rayTree, 1 << 30}};
  for (const Entry& e : entries) {
    if (e.name != name) continue;
    int64_t v = 0;
    const std::string_view text = eq == std::string_view::npos ? "" : assignment.substr(eq + 1);
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v < 1 || v > e.max)
      throw InputError(
          fmt::format("--limit {}: the value must be an integer from 1 to {}", assignment, e.max));
    *e.value = int(v);
    return;
  }
  std::vector<std::string_view> names;
  for (const Entry& e : entries) names.push_back(e.name);
  throw InputError(
      fmt::format("--limit {}: {}", assignment, unknownNameMessage("limit", name, names)));
}

std::string Limits::hint(std::string_view name) {
  return fmt::format("raise it with --limit {}=N", name);
}

}  // namespace kousen
