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

// p's control points on an interval (its Bernstein form: there p is a mean of them with
// weights ≥ 0), each with a bound on its rounding.
struct ControlPoints {
  double b[kMaxPolyDegree + 1], error[kMaxPolyDegree + 1];
  int n;

  ControlPoints() = default;
  // On [0, hi]: b_k = Σ_{i ≤ k} C(k, i) / C(n, i) · a_i with a_i = c_i · hi^i, the coefficients
  // for x = s / hi ∈ [0, 1].
  ControlPoints(const Polynomial& p, double hi) : n(p.degree) {
    static constexpr auto kBinomial = [] {
      std::array<std::array<double, kMaxPolyDegree + 1>, kMaxPolyDegree + 1> c{};
      for (int k = 0; k <= kMaxPolyDegree; ++k) {
        c[k][0] = 1;
        for (int i = 1; i <= k; ++i) c[k][i] = c[k][i - 1] * (k - i + 1) / i;
      }
      return c;
    }();
    double a[kMaxPolyDegree + 1], scale = 1;
    for (int i = 0; i <= n; ++i) a[i] = p.c[i] * scale, scale *= hi;
    // Each term rounds at most 2n + 3 times on its way (the powers of hi, the weights, the
    // products, the sum).
    const double gamma = (2 * n + 4) * 0x1p-53 / (1 - (2 * n + 4) * 0x1p-53);
    for (int k = 0; k <= n; ++k) {
      double sum = 0, bound = 0;
      for (int i = 0; i <= k; ++i) {
        const double term = kBinomial[k][i] / kBinomial[n][i] * a[i];
        sum += term, bound += std::abs(term);
      }
      b[k] = sum, error[k] = gamma * bound;
    }
  }

  // The two halves (de Casteljau): each point a mean of two, its error at most theirs plus
  // its own rounding.
  void split(ControlPoints& left, ControlPoints& right) const {
    double p[kMaxPolyDegree + 1], e[kMaxPolyDegree + 1];
    std::copy(b, b + n + 1, p), std::copy(error, error + n + 1, e);
    left.n = right.n = n;
    for (int level = 0; level <= n; ++level) {
      left.b[level] = p[0], left.error[level] = e[0];
      right.b[n - level] = p[n - level], right.error[n - level] = e[n - level];
      for (int k = 0; k < n - level; ++k) {
        p[k] = 0.5 * (p[k] + p[k + 1]);
        e[k] = 0.5 * (e[k] + e[k + 1]) + 0x1p-53 * std::abs(p[k]);
      }
    }
  }

  // 0 when all are of one sign beyond their rounding (p keeps that sign: no crossing), 1 when
  // they change sign exactly once, all beyond their rounding (Descartes' rule of signs for the
  // Bernstein basis: exactly one root inside), −1 when they do not tell.
  int crossings() const {
    int changes = 0, previous = 0;
    for (int k = 0; k <= n; ++k) {
      const int s = b[k] > error[k] ? 1 : b[k] < -error[k] ? -1 : 0;
      if (s == 0) return -1;
      changes += previous != 0 && s != previous;
      previous = s;
    }
    return changes <= 1 ? changes : -1;
  }
};

// The first crossing of p in (lo, hi], given its control points there: halves whose points do
// not tell are split again, left first, down to `depth` levels; below that, the derivatives.
std::optional<double> firstCrossing(const Polynomial& p, const ControlPoints& control, double lo,
                                    double hi, int depth) {
  switch (control.crossings()) {
    case 0:
      return std::nullopt;
    case 1: {
      const double fa = p(lo), fb = p(hi);
      if (sign(fa) != 0 && fb != 0 && sign(fa) != sign(fb))
        return refine(p, derivative(p), lo, hi, sign(fa));
      break;
    }
    default:
      if (depth > 0) {
        ControlPoints left, right;
        control.split(left, right);
        const double mid = 0.5 * (lo + hi);
        if (mid > lo && mid < hi) {
          if (const auto r = firstCrossing(p, left, lo, mid, depth - 1)) return r;
          return firstCrossing(p, right, mid, hi, depth - 1);
        }
      }
      break;
  }
  double root;
  if (crossings(p, lo, hi, &root, true) == 0) return std::nullopt;
  return root;
}

}  // namespace

std::optional<double> firstCrossing(const Polynomial& p, double lo, double hi) {
  // Control points decide most pieces (the metaball intersector's, which start at 0) at once,
  // or after a few splits: no crossing, or one to narrow down. The rest are isolated through
  // the derivatives.
  Polynomial q = p;
  while (q.degree > 0 && q.c[q.degree] == 0) --q.degree;
  if (lo == 0 && hi > 0 && q.degree >= 1) return firstCrossing(q, ControlPoints(q, hi), 0, hi, 4);
  double root;
  if (crossings(p, lo, hi, &root, true) == 0) return std::nullopt;
  return root;
}

}  // namespace kousen
