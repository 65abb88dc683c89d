#include "kousen/scene/description.h"

#include <fmt/format.h>

#include "kousen/util/error.h"

namespace kousen {

Origin Origin::child(std::string_view key) const {
  return {file, path.empty() ? std::string(key) : fmt::format("{}.{}", path, key)};
}

Origin Origin::at(size_t index) const { return {file, fmt::format("{}[{}]", path, index)}; }

void Origin::fail(const std::string& what) const {
  throw InputError(fmt::format("{}: {}: {}", file, path.empty() ? "(top level)" : path, what));
}

Transform makeTransform(const TransformDesc& steps) {
  Transform t;
  for (const TransformStep& s : steps)
    t = t.then(std::visit(
        [](const auto& step) {
          using T = std::decay_t<decltype(step)>;
          if constexpr (std::is_same_v<T, ScaleStep>) {
            return Transform::scale(step.factors);
          } else if constexpr (std::is_same_v<T, RotateStep>) {
            return Transform::rotate(step.axis, step.degrees);
          } else if constexpr (std::is_same_v<T, TranslateStep>) {
            return Transform::translate(step.offset);
          } else {
            Matrix4 inv;
            step.m.inverse(&inv);  // validate() refused singular matrices
            return Transform(step.m, inv);
          }
        },
        s.step));
  return t;
}

}  // namespace kousen
