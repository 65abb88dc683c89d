#include "kousen/scene/import_common.h"

#include <fmt/format.h>

#include <utility>

namespace kousen {

Origin importedOrigin(const std::string& file, int line, const std::string& what) {
  return {fmt::format("{}:{}", file, line), what};
}

Colour colourOf(const Vec3& v) { return {{v.x, v.y, v.z}, false}; }

TransformDesc transformSteps(const Transform& t, const Origin& owner) {
  return {TransformStep{owner.child("transform").at(0), MatrixStep{t.matrix()}}};
}

CameraDesc importedCamera(const Transform& worldFromCamera, const Vec3& imageRight, double right,
                          double top) {
  CameraDesc c;
  c.eye = worldFromCamera.point({0, 0, 0});
  const Vec3 y = normalize(worldFromCamera.vector({0, 1, 0})),
             z = normalize(worldFromCamera.vector({0, 0, 1}));
  c.view = z, c.up = y;
  ScreenDesc s;
  s.left = float(-right), s.right = float(right), s.bottom = float(-top), s.top = float(top);
  s.distance = 1;
  if (dot(cross(z, y), worldFromCamera.vector(imageRight)) < 0) std::swap(s.left, s.right);
  c.screen = s;
  return c;
}

std::optional<std::pair<Vec3, Vec3>> metalIndex(const std::string& symbol) {
  struct Metal {
    const char* symbol;
    Vec3 eta, k;
  };
  static constexpr Metal kMetals[] = {
      {"Au", {0.143f, 0.374f, 1.442f}, {3.983f, 2.385f, 1.603f}},
      {"Ag", {0.155f, 0.117f, 0.138f}, {4.828f, 3.122f, 2.147f}},
      {"Al", {1.657f, 0.880f, 0.521f}, {9.224f, 6.270f, 4.837f}},
      {"Cu", {0.200f, 0.924f, 1.102f}, {3.912f, 2.452f, 2.142f}},
      {"CuZn", {0.444f, 0.527f, 1.094f}, {3.695f, 2.765f, 1.829f}},
  };
  for (const Metal& m : kMetals)
    if (symbol == m.symbol) return std::pair{m.eta, m.k};
  return std::nullopt;
}

}  // namespace kousen
