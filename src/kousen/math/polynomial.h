#pragma once
// Real roots of polynomials of low degree on an interval, isolated exactly: the roots of the
// derivative (found recursively, down to a line) cut the interval into pieces on which the
// polynomial is monotonic, so each piece holds at most one root and has it exactly when the
// ends differ in sign; a safeguarded Newton iteration then narrows the bracket to double
// precision. No sampling: a crossing cannot be stepped over. Only even-multiplicity touching
// points (tangencies, where the sign does not change) are not reported, and those are not
// crossings.

#include <array>
#include <optional>

namespace kousen {

inline constexpr int kMaxPolyDegree = 6;

// c[0] + c[1]·x + … + c[degree]·x^degree.
struct Polynomial {
  std::array<double, kMaxPolyDegree + 1> c{};
  int degree = 0;

  double operator()(double x) const {
    double v = c[degree];
    for (int i = degree - 1; i >= 0; --i) v = v * x + c[i];
    return v;
  }
};

// The first point of (lo, hi] where p changes sign (a root at hi counts; one at lo does not,
// as it belongs to whatever came before lo).
std::optional<double> firstCrossing(const Polynomial& p, double lo, double hi);

}  // namespace kousen
