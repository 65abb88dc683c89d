#include "kousen/geometry/triangle.h"

#include <cmath>

#include "kousen/math/float_bits.h"

namespace kousen {

std::optional<ShapeHit> Triangle::intersect(const Ray& ray) const {
  return intersectTriangle(ray, vertex(0), vertex(1), vertex(2));
}

SurfaceInteraction triangleSurface(const TriangleMesh& mesh, uint32_t index, const ShapeHit& hit) {
  const uint32_t* idx = &mesh.indices[3 * index];
  const Vec3 &p0 = mesh.positions[idx[0]], &p1 = mesh.positions[idx[1]],
             &p2 = mesh.positions[idx[2]];
  const float b0 = 1 - hit.u - hit.v, b1 = hit.u, b2 = hit.v;
  SurfaceInteraction si;
  // From barycentrics rather than o + t·d: the error bound is then independent of the ray.
  si.p = b0 * p0 + b1 * p1 + b2 * p2;
  si.pError = gamma(7) * (abs(b0 * p0) + abs(b1 * p1) + abs(b2 * p2));
  si.ng = normalize(cross(p1 - p0, p2 - p0));  // the lecture's face normal V1×V2
  si.ns = si.ng;
  if (!mesh.normals.empty()) {
    const Vec3 n =
        b0 * mesh.normals[idx[0]] + b1 * mesh.normals[idx[1]] + b2 * mesh.normals[idx[2]];
    const float len = length(n);
    if (len > 0 && std::isfinite(len)) {
      si.ns = n / len;
      si.ng = faceForward(si.ng, si.ns);  // the artist's normals say which side is out
    }
  }
  if (!mesh.uvs.empty()) {
    const Vec2 &t0 = mesh.uvs[idx[0]], &t1 = mesh.uvs[idx[1]], &t2 = mesh.uvs[idx[2]];
    si.uv = {b0 * t0.x + b1 * t1.x + b2 * t2.x, b0 * t0.y + b1 * t1.y + b2 * t2.y};
  } else {
    si.uv = {hit.u, hit.v};
  }
  return si;
}

void TriangleMesh::apply(const Transform& toWorld) {
  if (toWorld.isIdentity()) return;
  for (Vec3& p : positions) p = toWorld.point(p);
  for (Vec3& n : normals) n = toWorld.normal(n);
  // A mirror image turns counter-clockwise into clockwise: swap two corners so that the face
  // normal V1×V2 keeps pointing out.
  if (toWorld.swapsHandedness())
    for (size_t t = 0; t < triangleCount(); ++t) std::swap(indices[3 * t + 1], indices[3 * t + 2]);
}

bool TriangleMesh::isDegenerate(size_t t) const {
  const Vec3 &p0 = positions[indices[3 * t]], &p1 = positions[indices[3 * t + 1]],
             &p2 = positions[indices[3 * t + 2]];
  const float area2 = length(cross(p1 - p0, p2 - p0));
  return !(area2 > 0) || !std::isfinite(area2);
}

Bounds3 Triangle::bounds() const {
  Bounds3 b;
  for (int k = 0; k < 3; ++k) b.extend(vertex(k));
  return b;
}

AreaSample sampleTriangle(const TriangleMesh& mesh, uint32_t index, const Vec2& u) {
  const uint32_t* idx = &mesh.indices[3 * index];
  return sampleTriangle(mesh.positions[idx[0]], mesh.positions[idx[1]], mesh.positions[idx[2]], u);
}

AreaSample sampleTriangle(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec2& u) {
  const float s = std::sqrt(u.x);
  const float b1 = s * (1 - u.y), b2 = s * u.y;  // uniform over the triangle
  const Vec3 c = cross(p1 - p0, p2 - p0);
  const float twiceArea = length(c);
  return {p0 + (p1 - p0) * b1 + (p2 - p0) * b2, c / twiceArea, 0.5f * twiceArea};
}

}  // namespace kousen
