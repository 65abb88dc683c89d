#include "kousen/geometry/metaballs.h"

#include <algorithm>
#include <cmath>

#include "kousen/math/float_bits.h"
#include "kousen/math/polynomial.h"

namespace kousen {

namespace {

// Groups of up to this many balls are searched ball by ball rather than through their tree.
constexpr size_t kFewBalls = 8;

// The kernel's coefficients in y, and of its derivative df/dy.
struct KernelPoly {
  std::array<double, 4> f;
  int degree;
};

KernelPoly kernelPoly(Metaballs::Kernel k) {
  if (k == Metaballs::Kernel::kQuartic) return {{1, -2, 1, 0}, 2};
  return {{1, -22.0 / 9, 17.0 / 9, -4.0 / 9}, 3};
}

// A ball's influence along a ray: the parameter interval inside its sphere, and the most it
// can add to F there (s·f at the closest approach; 0 for negative balls).
struct Span {
  double t0, t1;
  double peak;
  uint32_t ball;
};

struct Event {
  double t;
  uint32_t span;
  bool enters;
};

double kernelAt(const KernelPoly& k, double y) {
  double f = k.f[k.degree];
  for (int j = k.degree - 1; j >= 0; --j) f = f * y + k.f[j];
  return f;
}

}  // namespace

Metaballs::Metaballs(std::vector<Ball> balls, float threshold, Kernel kernel)
    : threshold_(threshold), kernel_(kernel) {
  std::vector<Bounds3> boxes;
  for (const Ball& b : balls) {
    const Bounds3 box{b.center - Vec3{b.radius}, b.center + Vec3{b.radius}};
    boxes.push_back(box);
    // Only positive balls can raise F to a positive threshold: the surface lies within them.
    if (b.strength > 0) bounds_ = {min(bounds_.lo, box.lo), max(bounds_.hi, box.hi)};
  }
  tree_ = BvhTree(boxes);
  for (uint32_t i : tree_.order()) balls_.push_back(balls[i]);
}

double Metaballs::field(const Vec3& p) const {
  const KernelPoly k = kernelPoly(kernel_);
  double sum = 0;
  tree_.visitContaining(p, [&](uint32_t slot) {
    const Ball& b = balls_[slot];
    const double dx = double(p.x) - b.center.x, dy = double(p.y) - b.center.y,
                 dz = double(p.z) - b.center.z;
    const double y = (dx * dx + dy * dy + dz * dz) / (double(b.radius) * b.radius);
    if (y < 1) sum += b.strength * kernelAt(k, y);
  });
  return sum;
}

Vec3 Metaballs::gradient(const Vec3& p) const {
  const KernelPoly k = kernelPoly(kernel_);
  double g[3] = {0, 0, 0};
  tree_.visitContaining(p, [&](uint32_t slot) {
    const Ball& b = balls_[slot];
    const double d[3] = {double(p.x) - b.center.x, double(p.y) - b.center.y,
                         double(p.z) - b.center.z};
    const double r2 = double(b.radius) * b.radius;
    const double y = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / r2;
    if (y >= 1) return;
    double df = k.degree * k.f[k.degree];  // df/dy
    for (int i = k.degree - 1; i >= 1; --i) df = df * y + i * k.f[i];
    // ∇y = 2(P − C)/R²
    for (int a = 0; a < 3; ++a) g[a] += b.strength * df * 2 * d[a] / r2;
  });
  return {float(g[0]), float(g[1]), float(g[2])};
}

std::optional<ShapeHit> Metaballs::intersect(const Ray& ray) const {
  thread_local std::vector<Span> spans;
  thread_local std::vector<Event> events;
  thread_local std::vector<uint32_t> active;
  spans.clear();
  const double o[3] = {ray.o.x, ray.o.y, ray.o.z}, d[3] = {ray.d.x, ray.d.y, ray.d.z};
  const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double tMax = ray.tMax;

  // 1. The balls whose influence sphere the ray crosses, with their parameter intervals.
  const KernelPoly k = kernelPoly(kernel_);
  const auto span = [&](uint32_t slot) {
    const Ball& b = balls_[slot];
    const double f[3] = {o[0] - b.center.x, o[1] - b.center.y, o[2] - b.center.z};
    const double fd = f[0] * d[0] + f[1] * d[1] + f[2] * d[2];
    const double r2 = double(b.radius) * b.radius;
    // Distance² from the centre to the line, without cancellation.
    double l2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double la = f[a] - d[a] * (fd / dd);
      l2 += la * la;
    }
    if (l2 >= r2) return false;
    const double h = std::sqrt((r2 - l2) / dd);
    const double tc = -fd / dd;
    const double t0 = std::max(tc - h, 0.0), t1 = std::min(tc + h, tMax);
    if (!(t0 < t1)) return false;
    double peak = 0;
    if (b.strength > 0) {
      const double tClosest = std::clamp(tc, t0, t1);
      double y = 0;
      for (int a = 0; a < 3; ++a) y += (f[a] + tClosest * d[a]) * (f[a] + tClosest * d[a]);
      peak = b.strength * kernelAt(k, std::min(1.0, y / r2));
    }
    spans.push_back({t0, t1, peak, slot});
    return false;
  };
  // A few balls are tested one after the other: their boxes would cost as much as they do.
  if (balls_.size() <= kFewBalls) {
    if (!isFinite(ray.o) || !isFinite(ray.d)) return std::nullopt;
    for (uint32_t slot = 0; slot < balls_.size(); ++slot) span(slot);
  } else {
    tree_.traverse(ray, ray.tMax, span);
  }
  if (spans.empty()) return std::nullopt;

  // 2. Sweep the pieces between interval ends in order, keeping the set of balls in effect.
  events.clear();
  for (uint32_t i = 0; i < spans.size(); ++i) {
    events.push_back({spans[i].t0, i, true});
    events.push_back({spans[i].t1, i, false});
  }
  std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.t < b.t || (a.t == b.t && a.enters < b.enters);  // leave before entering
  });
  active.clear();
  const double T = threshold_;
  double peakSum = 0;  // Σ peaks of the active spans: a first, cheap bound of F on the piece
  for (size_t e = 0; e + 1 < events.size(); ++e) {
    const Event& ev = events[e];
    if (ev.enters) {
      active.push_back(spans[ev.span].ball);
      peakSum += spans[ev.span].peak;
    } else {
      active.erase(std::find(active.begin(), active.end(), spans[ev.span].ball));
      peakSum = active.empty() ? 0 : peakSum - spans[ev.span].peak;
    }
    const double ta = ev.t, tb = events[e + 1].t;
    if (!(tb > ta) || active.empty() || peakSum < T * (1 - 1e-9)) continue;
    // An upper bound of F on the piece: f falls with y, so a positive ball gives at most
    // s·f(y at its closest approach within the piece); negative balls only lower F. If even
    // that cannot reach T there is no crossing in this piece, and no polynomial to build.
    double reach = 0;
    for (uint32_t i : active) {
      const Ball& b = balls_[i];
      if (b.strength <= 0) continue;
      double g[3];
      for (int a = 0; a < 3; ++a) g[a] = o[a] - b.center[a];
      const double tc = std::clamp(-(g[0] * d[0] + g[1] * d[1] + g[2] * d[2]) / dd, ta, tb);
      double y = 0;
      for (int a = 0; a < 3; ++a) y += (g[a] + tc * d[a]) * (g[a] + tc * d[a]);
      reach += b.strength * kernelAt(k, std::min(1.0, y / (double(b.radius) * b.radius)));
    }
    if (reach < T) continue;

    // F(ta + s) − T as a polynomial in the local parameter s ∈ [0, tb − ta].
    Polynomial p;
    p.degree = 2 * k.degree;
    p.c[0] = -T;
    for (uint32_t i : active) {
      const Ball& b = balls_[i];
      const double inv = 1 / (double(b.radius) * b.radius);
      double g[3];
      for (int a = 0; a < 3; ++a) g[a] = o[a] + ta * d[a] - b.center[a];
      // y(s) = A s² + B s + C, with C the ball's y at the piece's start.
      const double A = dd * inv;
      const double B = 2 * (g[0] * d[0] + g[1] * d[1] + g[2] * d[2]) * inv;
      const double C = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) * inv;
      if (kernel_ == Kernel::kQuartic) {
        // (1 − y)² expanded at once, from 1 − C rather than through C² − 2C + 1, which
        // cancels near the influence sphere's edge (C near 1).
        const double g0 = 1 - C, g1 = -B, g2 = -A, s = b.strength;
        p.c[0] += s * (g0 * g0);
        p.c[1] += s * (2 * g0 * g1);
        p.c[2] += s * (g1 * g1 + 2 * g0 * g2);
        p.c[3] += s * (2 * g1 * g2);
        p.c[4] += s * (g2 * g2);
        continue;
      }
      // f(y(s)) by Horner's scheme on polynomials in s.
      std::array<double, kMaxPolyDegree + 1> acc{};
      acc[0] = k.f[k.degree];
      int accDegree = 0;
      for (int j = k.degree - 1; j >= 0; --j) {
        std::array<double, kMaxPolyDegree + 1> next{};
        for (int m = 0; m <= accDegree; ++m) {
          next[m] += acc[m] * C;
          next[m + 1] += acc[m] * B;
          next[m + 2] += acc[m] * A;
        }
        next[0] += k.f[j];
        acc = next;
        accDegree += 2;
      }
      for (int m = 0; m <= accDegree; ++m) p.c[m] += b.strength * acc[m];
    }
    if (auto s = firstCrossing(p, 0, tb - ta)) {
      const double t = ta + *s;
      if (t > 0 && t < tMax) return ShapeHit{float(t)};
    }
  }
  return std::nullopt;
}

SurfaceInteraction Metaballs::surface(const Ray& ray, const ShapeHit& hit, bool) const {
  SurfaceInteraction si;
  si.p = ray.at(hit.t);
  si.pError = gamma(8) * (abs(ray.o) + abs(ray.d * hit.t));
  const Vec3 g = gradient(si.p);
  const float len = length(g);
  si.ng = len > 0 && std::isfinite(len) ? -g / len : -normalize(ray.d);
  si.ns = si.ng;
  si.uv = {0, 0};
  return si;
}

}  // namespace kousen
