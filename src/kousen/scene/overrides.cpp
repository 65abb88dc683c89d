#include "kousen/scene/overrides.h"

#include <fmt/format.h>

#include <cctype>

#include "kousen/util/error.h"

namespace kousen {

Override parseOverride(const std::string& argument) {
  const size_t equals = argument.find('=');
  if (equals == std::string::npos || equals == 0)
    throw InputError(fmt::format("-D {}: expected PATH=VALUE, e.g. -D camera.fov=30", argument));
  return {argument.substr(0, equals), argument.substr(equals + 1)};
}

bool isParameterName(const std::string& path) {
  return path.find_first_of(".[]") == std::string::npos;
}

void applyOverride(nlohmann::json& scene, const Override& o, const std::string& fileName) {
  auto fail = [&](const std::string& why) {
    throw InputError(fmt::format("{}: -D {}: {}", fileName, o.path, why));
  };
  if (o.path.empty()) fail("an empty path");
  nlohmann::json* at = &scene;
  std::string walked;  // the path so far, for messages
  for (size_t i = 0; i < o.path.size();) {
    if (o.path[i] == '[') {
      const size_t close = o.path.find(']', i);
      const std::string digits =
          o.path.substr(i + 1, close == std::string::npos ? 0 : close - i - 1);
      if (close == std::string::npos || digits.empty() ||
          digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9)
        fail(fmt::format("expected an index such as [2] after '{}'", walked));
      const size_t index = std::stoul(digits);
      if (!at->is_array()) fail(fmt::format("'{}' is not a list", walked));
      if (index >= at->size())
        fail(fmt::format("'{}' has {} element{}, no [{}]", walked, at->size(),
                         at->size() == 1 ? "" : "s", index));
      at = &(*at)[index];
      walked += "[" + digits + "]";
      i = close + 1;
    } else {
      if (o.path[i] == '.') {
        if (walked.empty()) fail("a path starts with a key");
        ++i;
      }
      const size_t end = std::min(o.path.find_first_of(".[", i), o.path.size());
      const std::string key = o.path.substr(i, end - i);
      if (key.empty()) fail(fmt::format("an empty key after '{}'", walked));
      if (at->is_null()) *at = nlohmann::json::object();
      if (!at->is_object())
        fail(fmt::format("'{}' is {}, not an object with keys",
                         walked.empty() ? "the scene" : walked, at->type_name()));
      at = &(*at)[key];
      walked += (walked.empty() ? "" : ".") + key;
      i = end;
    }
  }
  try {
    *at = nlohmann::json::parse(o.value);
  } catch (const nlohmann::json::exception&) {
    *at = o.value;  // not JSON: a string, such as a material's name
  }
}

}  // namespace kousen
