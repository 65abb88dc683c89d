#pragma once
// Affine transforms as 4x4 matrices. Points, vectors and normals transform differently; the
// inverse is kept alongside so that normals use the inverse transpose without re-inverting.

#include <array>

#include "kousen/math/vec.h"

namespace kousen {

struct Matrix4 {
  std::array<std::array<float, 4>, 4> m{};  // row-major: m[row][col]

  static Matrix4 identity();
  Matrix4 operator*(const Matrix4& o) const;
  // Returns false when the matrix is singular (or not finite).
  bool inverse(Matrix4* out) const;
};

class Transform {
 public:
  Transform() : m_(Matrix4::identity()), inv_(Matrix4::identity()) {}
  Transform(const Matrix4& m, const Matrix4& inv) : m_(m), inv_(inv) {}

  static Transform translate(const Vec3& d);
  static Transform scale(const Vec3& s);
  // Rotation by `degrees` about `axis` (right-handed, axis need not be unit length).
  static Transform rotate(const Vec3& axis, float degrees);

  // Applies `other` after this transform: (this.then(other))(p) = other(this(p)).
  Transform then(const Transform& other) const;

  Transform inverse() const { return {inv_, m_}; }
  const Matrix4& matrix() const { return m_; }

  Vec3 point(const Vec3& p) const;
  // The transformed point and, in *error, a bound on its absolute error given the bound
  // `pError` on p's (pbrt, 3rd ed., sec. 3.9.4): the old error carried through the matrix,
  // plus the rounding of the products and sums (γ₄: point() sums its four terms in order).
  Vec3 point(const Vec3& p, const Vec3& pError, Vec3* error) const;
  Vec3 vector(const Vec3& v) const;
  Vec3 normal(const Vec3& n) const;  // not normalized
  bool isIdentity() const;
  // Whether the transform mirrors space (negative determinant): triangle winding then flips.
  bool swapsHandedness() const;

 private:
  Matrix4 m_, inv_;
};

}  // namespace kousen
