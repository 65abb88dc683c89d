#include "kousen/geometry/sphere_mesh.h"

#include <cmath>
#include <numbers>

namespace kousen {

std::shared_ptr<TriangleMesh> makeSphereMesh(const Vec3& c, double radius, size_t triangles,
                                             bool bumpy) {
  // 2·nu·(nv − 1) triangles with nu = 2·nv.
  const int nv = std::max(3, int(std::sqrt(double(triangles) / 4))), nu = 2 * nv;
  auto mesh = std::make_shared<TriangleMesh>();
  auto push = [&](double x, double y, double z) {
    // In double, then rounded once: vertices far from the origin keep all the precision a
    // float has.
    mesh->positions.push_back({float(c.x + x), float(c.y + y), float(c.z + z)});
  };
  push(0, radius, 0);
  for (int j = 1; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double th = std::numbers::pi * j / nv, ph = 2 * std::numbers::pi * i / nu;
      const double r = radius * (bumpy ? 1 + 0.05 * std::sin(7 * th) * std::sin(9 * ph) +
                                             0.02 * std::sin(31 * th + 3) * std::cos(37 * ph)
                                       : 1);
      push(r * std::sin(th) * std::cos(ph), r * std::cos(th), r * std::sin(th) * std::sin(ph));
    }
  push(0, -radius, 0);
  const uint32_t south = uint32_t(mesh->positions.size() - 1);
  auto ring = [&](int j, int i) { return uint32_t(1 + (j - 1) * nu + (i % nu)); };
  auto& f = mesh->indices;
  for (int i = 0; i < nu; ++i) f.insert(f.end(), {0u, ring(1, i + 1), ring(1, i)});
  for (int j = 1; j + 1 < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      f.insert(f.end(), {ring(j, i), ring(j, i + 1), ring(j + 1, i + 1)});
      f.insert(f.end(), {ring(j, i), ring(j + 1, i + 1), ring(j + 1, i)});
    }
  for (int i = 0; i < nu; ++i) f.insert(f.end(), {south, ring(nv - 1, i), ring(nv - 1, i + 1)});
  return mesh;
}

}  // namespace kousen
