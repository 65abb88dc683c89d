#include "kousen/math/polynomial.h"

#include <cmath>

namespace kousen {

namespace {

int sign(double v) { return (v > 0) - (v < 0); }

Polynomial derivative(const Polynomial& p) {
  Polynomial d;
  d.degree = p.degree - 1;
  for (int i = 1; i <= p.degree; ++i) d.c[i - 1] = i * p.c[i];
  return d;
}

// The root of p in [a, b], given that p is monotonic there and p(a), p(b) differ in sign (or
// p(b) = 0).
double refine(const Polynomial& p, const Polynomial& dp, double a, double b, int signA) {
  double x = 0.5 * (a + b);
  for (int i = 0; i < 100; ++i) {
    const double fx = p(x);
    if (fx == 0) return x;
    if (sign(fx) == signA)
      a = x;
    else
      b = x;
    if (!(b - a > 4e-16 * (std::abs(a) + std::abs(b)) + 1e-300)) break;
    const double step = fx / dp(x);
    const double newton = x - step;
    // Newton where it stays well inside the bracket, bisection otherwise.
    x = (newton > a && newton < b && std::isfinite(newton)) ? newton : 0.5 * (a + b);
  }
  return x;
}

// Every point of (lo, hi] where p changes sign, ascending, into `out`; returns how many.
int crossings(const Polynomial& p, double lo, double hi, double* out, bool firstOnly) {
  Polynomial q = p;
  while (q.degree > 0 && q.c[q.degree] == 0) --q.degree;
  if (q.degree == 0) return 0;
  // Split (lo, hi] where the derivative vanishes; q is monotonic between the splits.
  double splits[kMaxPolyDegree + 1];
  int n = 0;
  const Polynomial dq = derivative(q);
  if (q.degree >= 2) n = crossings(dq, lo, hi, splits, false);
  int count = 0;
  double a = lo;
  double fa = q(a);
  for (int i = 0; i <= n; ++i) {
    const double b = i < n ? splits[i] : hi;
    if (!(b > a)) continue;
    const double fb = q(b);
    if (sign(fa) != 0 && (fb == 0 || sign(fa) != sign(fb))) {
      out[count++] = fb == 0 ? b : refine(q, dq, a, b, sign(fa));
      if (firstOnly) return count;
    }
    a = b;
    fa = fb;
  }
  return count;
}

}  // namespace

std::optional<double> firstCrossing(const Polynomial& p, double lo, double hi) {
  double root;
  if (crossings(p, lo, hi, &root, true) == 0) return std::nullopt;
  return root;
}

}  // namespace kousen
