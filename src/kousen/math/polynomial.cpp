#include "kousen/math/polynomial.h"

#include <array>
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

// The root of p in [a, b], given that p(a), p(b) differ in sign (or p(b) = 0) and p has one
// root there (it is monotonic there, or its control points say so).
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

// What the control points of p on [0, hi] say (its Bernstein form: there p is a mean of them
// with weights ≥ 0): kNone when all are of one sign beyond their
// rounding (p keeps that sign: no crossing), kOne when they change sign exactly once, all
// beyond their rounding (Descartes' rule of signs for the Bernstein basis: exactly one root in
// (0, hi)), else kUnknown.
enum class Control { kNone, kOne, kUnknown };

Control controlPoints(const Polynomial& p, double hi) {
  const int n = p.degree;
  // a_i: p's coefficients for x = s / hi ∈ [0, 1]; b_k = Σ_{i ≤ k} C(k, i) / C(n, i) · a_i.
  double a[kMaxPolyDegree + 1], scale = 1;
  for (int i = 0; i <= n; ++i) a[i] = p.c[i] * scale, scale *= hi;
  static constexpr auto kBinomial = [] {
    std::array<std::array<double, kMaxPolyDegree + 1>, kMaxPolyDegree + 1> c{};
    for (int k = 0; k <= kMaxPolyDegree; ++k) {
      c[k][0] = 1;
      for (int i = 1; i <= k; ++i) c[k][i] = c[k][i - 1] * (k - i + 1) / i;
    }
    return c;
  }();
  // Each term rounds at most 2n + 3 times on its way (the powers of hi, the weights, the
  // products, the sum).
  const double gamma = (2 * n + 4) * 0x1p-53 / (1 - (2 * n + 4) * 0x1p-53);
  int signs = 0, previous = 0;
  for (int k = 0; k <= n; ++k) {
    double b = 0, bound = 0;
    for (int i = 0; i <= k; ++i) {
      const double term = kBinomial[k][i] / kBinomial[n][i] * a[i];
      b += term, bound += std::abs(term);
    }
    const int s = b > gamma * bound ? 1 : b < -gamma * bound ? -1 : 0;
    if (s == 0) return Control::kUnknown;
    signs += previous != 0 && s != previous;
    previous = s;
  }
  return signs == 0 ? Control::kNone : signs == 1 ? Control::kOne : Control::kUnknown;
}

}  // namespace

std::optional<double> firstCrossing(const Polynomial& p, double lo, double hi) {
  // The control points decide most pieces at once, from a piece's start (the metaball
  // intersector's): none, or one crossing to narrow down. The rest are isolated through the
  // derivatives.
  if (lo == 0 && hi > 0 && p.degree >= 1) {
    switch (controlPoints(p, hi)) {
      case Control::kNone:
        return std::nullopt;
      case Control::kOne: {
        const double fa = p(0), fb = p(hi);
        if (sign(fa) != 0 && fb != 0 && sign(fa) != sign(fb))
          return refine(p, derivative(p), 0, hi, sign(fa));
        break;
      }
      case Control::kUnknown:
        break;
    }
  }
  double root;
  if (crossings(p, lo, hi, &root, true) == 0) return std::nullopt;
  return root;
}

}  // namespace kousen
