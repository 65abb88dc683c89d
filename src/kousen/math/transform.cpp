#include "kousen/math/transform.h"

#include <cmath>
#include <numbers>

#include "kousen/math/float_bits.h"

namespace kousen {

Matrix4 Matrix4::identity() {
  Matrix4 r;
  for (int i = 0; i < 4; ++i) r.m[i][i] = 1;
  return r;
}

Matrix4 Matrix4::operator*(const Matrix4& o) const {
  Matrix4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += double(m[i][k]) * o.m[k][j];
      r.m[i][j] = float(s);
    }
  return r;
}

bool Matrix4::inverse(Matrix4* out) const {
  // Gauss-Jordan elimination with partial pivoting, in double for accuracy.
  double a[4][8];
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      a[i][j] = m[i][j];
      a[i][j + 4] = i == j ? 1 : 0;
    }
  for (int c = 0; c < 4; ++c) {
    int pivot = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
    if (!(std::abs(a[pivot][c]) > 1e-30)) return false;
    if (pivot != c)
      for (int j = 0; j < 8; ++j) std::swap(a[c][j], a[pivot][j]);
    const double inv = 1.0 / a[c][c];
    for (int j = 0; j < 8; ++j) a[c][j] *= inv;
    for (int r = 0; r < 4; ++r) {
      if (r == c) continue;
      const double f = a[r][c];
      for (int j = 0; j < 8; ++j) a[r][j] -= f * a[c][j];
    }
  }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      out->m[i][j] = float(a[i][j + 4]);
      if (!std::isfinite(out->m[i][j])) return false;
    }
  return true;
}

Transform Transform::translate(const Vec3& d) {
  Matrix4 m = Matrix4::identity(), inv = Matrix4::identity();
  for (int i = 0; i < 3; ++i) {
    m.m[i][3] = d[i];
    inv.m[i][3] = -d[i];
  }
  return {m, inv};
}

Transform Transform::scale(const Vec3& s) {
  Matrix4 m = Matrix4::identity(), inv = Matrix4::identity();
  for (int i = 0; i < 3; ++i) {
    m.m[i][i] = s[i];
    inv.m[i][i] = 1 / s[i];
  }
  return {m, inv};
}

Transform Transform::rotate(const Vec3& axis, float degrees) {
  const Vec3 a = normalize(axis);
  const double theta = degrees * std::numbers::pi / 180.0;
  const double s = std::sin(theta), c = std::cos(theta);
  // Rodrigues' rotation formula; the inverse of a rotation is its transpose.
  Matrix4 m = Matrix4::identity();
  m.m[0][0] = float(a.x * a.x + (1 - a.x * a.x) * c);
  m.m[0][1] = float(a.x * a.y * (1 - c) - a.z * s);
  m.m[0][2] = float(a.x * a.z * (1 - c) + a.y * s);
  m.m[1][0] = float(a.x * a.y * (1 - c) + a.z * s);
  m.m[1][1] = float(a.y * a.y + (1 - a.y * a.y) * c);
  m.m[1][2] = float(a.y * a.z * (1 - c) - a.x * s);
  m.m[2][0] = float(a.x * a.z * (1 - c) - a.y * s);
  m.m[2][1] = float(a.y * a.z * (1 - c) + a.x * s);
  m.m[2][2] = float(a.z * a.z + (1 - a.z * a.z) * c);
  Matrix4 inv = Matrix4::identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) inv.m[i][j] = m.m[j][i];
  return {m, inv};
}

Transform Transform::then(const Transform& other) const {
  return {other.m_ * m_, inv_ * other.inv_};
}

Vec3 Transform::point(const Vec3& p) const {
  Vec3 r;
  for (int i = 0; i < 3; ++i)
    r[i] = m_.m[i][0] * p.x + m_.m[i][1] * p.y + m_.m[i][2] * p.z + m_.m[i][3];
  return r;
}

Vec3 Transform::point(const Vec3& p, const Vec3& pError, Vec3* error) const {
  for (int i = 0; i < 3; ++i) {
    const auto& row = m_.m[i];
    (*error)[i] = (gamma(4) + 1) * (std::abs(row[0]) * pError.x + std::abs(row[1]) * pError.y +
                                    std::abs(row[2]) * pError.z) +
                  gamma(4) * (std::abs(row[0] * p.x) + std::abs(row[1] * p.y) +
                              std::abs(row[2] * p.z) + std::abs(row[3]));
  }
  return point(p);
}

Vec3 Transform::vector(const Vec3& v) const {
  Vec3 r;
  for (int i = 0; i < 3; ++i) r[i] = m_.m[i][0] * v.x + m_.m[i][1] * v.y + m_.m[i][2] * v.z;
  return r;
}

Vec3 Transform::normal(const Vec3& n) const {
  Vec3 r;  // multiply by the transpose of the inverse
  for (int i = 0; i < 3; ++i) r[i] = inv_.m[0][i] * n.x + inv_.m[1][i] * n.y + inv_.m[2][i] * n.z;
  return r;
}

bool Transform::swapsHandedness() const {
  const auto& a = m_.m;
  const double det = double(a[0][0]) * (double(a[1][1]) * a[2][2] - double(a[1][2]) * a[2][1]) -
                     double(a[0][1]) * (double(a[1][0]) * a[2][2] - double(a[1][2]) * a[2][0]) +
                     double(a[0][2]) * (double(a[1][0]) * a[2][1] - double(a[1][1]) * a[2][0]);
  return det < 0;
}

bool Transform::isIdentity() const {
  const Matrix4 id = Matrix4::identity();
  return m_.m == id.m;
}

}  // namespace kousen
