#include "kousen/math/animated_transform.h"

#include <algorithm>
#include <cmath>

namespace kousen {

namespace {

using M3 = std::array<std::array<double, 3>, 3>;

M3 transpose(const M3& a) {
  M3 t;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t[i][j] = a[j][i];
  return t;
}
M3 multiply(const M3& a, const M3& b) {
  M3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}
double determinant(const M3& a) {
  return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
         a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}
M3 inverse(const M3& a) {
  const double d = 1 / determinant(a);
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
      r[i][j] = (a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1]) * d;
    }
  return r;
}
double frobenius(const M3& a) {
  double s = 0;
  for (const auto& row : a)
    for (double v : row) s += v * v;
  return std::sqrt(s);
}

// Shepperd's method: the quaternion of a rotation matrix from its largest diagonal term.
void toQuaternion(const M3& r, double q[4]) {
  const double trace = r[0][0] + r[1][1] + r[2][2];
  if (trace > 0) {
    const double s = 2 * std::sqrt(trace + 1);
    q[0] = s / 4, q[1] = (r[2][1] - r[1][2]) / s, q[2] = (r[0][2] - r[2][0]) / s,
    q[3] = (r[1][0] - r[0][1]) / s;
    return;
  }
  int i = 0;
  if (r[1][1] > r[i][i]) i = 1;
  if (r[2][2] > r[i][i]) i = 2;
  const int j = (i + 1) % 3, k = (i + 2) % 3;
  const double s = 2 * std::sqrt(1 + r[i][i] - r[j][j] - r[k][k]);
  q[0] = (r[k][j] - r[j][k]) / s;
  q[1 + i] = s / 4;
  q[1 + j] = (r[j][i] + r[i][j]) / s;
  q[1 + k] = (r[k][i] + r[i][k]) / s;
}

M3 fromQuaternion(const double q[4]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
           {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
           {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

}  // namespace

AnimatedTransform::Parts AnimatedTransform::decompose(const Matrix4& m) {
  Parts p;
  M3 a;
  for (int i = 0; i < 3; ++i) {
    p.translation[i] = m.m[i][3];
    for (int j = 0; j < 3; ++j) a[i][j] = m.m[i][j];
  }
  // Polar decomposition: averaging a matrix with its inverse transpose converges to the
  // nearest rotation (or reflection); the rest is the symmetric stretch.
  M3 r = a;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const M3 it = transpose(inverse(r));
    double change = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const double next = 0.5 * (r[i][j] + it[i][j]);
        change = std::max(change, std::abs(next - r[i][j]));
        r[i][j] = next;
      }
    if (change < 1e-12) break;
  }
  if (determinant(r) < 0)  // a mirror: keep the rotation proper, the stretch takes the sign
    for (auto& row : r)
      for (double& v : row) v = -v;
  const M3 s = multiply(transpose(r), a);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p.stretch[i][j] = s[i][j];
  toQuaternion(r, p.rotation);
  return p;
}

AnimatedTransform::AnimatedTransform(const Transform& start, const Transform& end)
    : start_(start), end_(end), a_(decompose(start.matrix())), b_(decompose(end.matrix())) {
  double d = 0;
  for (int i = 0; i < 4; ++i) d += a_.rotation[i] * b_.rotation[i];
  if (d < 0) {  // q and −q are the same rotation: take the shorter way round
    for (double& v : b_.rotation) v = -v;
    d = -d;
  }
  angle_ = 2 * std::acos(std::min(1.0, d));
}

Transform AnimatedTransform::at(float time) const {
  if (time <= 0) return start_;
  if (time >= 1) return end_;
  const double t = time;
  double q[4];
  const double half = angle_ / 2;
  if (half < 1e-6) {
    for (int i = 0; i < 4; ++i) q[i] = (1 - t) * a_.rotation[i] + t * b_.rotation[i];
  } else {
    const double wa = std::sin((1 - t) * half) / std::sin(half),
                 wb = std::sin(t * half) / std::sin(half);
    for (int i = 0; i < 4; ++i) q[i] = wa * a_.rotation[i] + wb * b_.rotation[i];
  }
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& v : q) v /= norm;
  M3 s;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s[i][j] = (1 - t) * a_.stretch[i][j] + t * b_.stretch[i][j];
  const M3 rs = multiply(fromQuaternion(q), s);
  Matrix4 m = Matrix4::identity();
  for (int i = 0; i < 3; ++i) {
    m.m[i][3] = float((1 - t) * a_.translation[i] + t * b_.translation[i]);
    for (int j = 0; j < 3; ++j) m.m[i][j] = float(rs[i][j]);
  }
  Matrix4 inv;
  if (!m.inverse(&inv)) return time < 0.5f ? start_ : end_;  // a stretch passing through 0
  return {m, inv};
}

double AnimatedTransform::maxSpeed(double radius) const {
  // d/dt (T + R S x) = ΔT + R' S x + R ΔS x, with |R' v| ≤ angle·|v| (slerp turns at a
  // constant rate) and |S x| ≤ max(‖S₀‖, ‖S₁‖)·|x| (S is their mix; Frobenius ≥ spectral).
  M3 sa, sb, ds;
  double dt2 = 0;
  for (int i = 0; i < 3; ++i) {
    dt2 += (b_.translation[i] - a_.translation[i]) * (b_.translation[i] - a_.translation[i]);
    for (int j = 0; j < 3; ++j) {
      sa[i][j] = a_.stretch[i][j], sb[i][j] = b_.stretch[i][j];
      ds[i][j] = sb[i][j] - sa[i][j];
    }
  }
  return std::sqrt(dt2) +
         (angle_ * std::max(frobenius(sa), frobenius(sb)) + frobenius(ds)) * radius;
}

}  // namespace kousen
