#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "kousen/geometry/metaballs.h"
#include "kousen/geometry/sphere.h"
#include "kousen/math/polynomial.h"
#include "test_util.h"

namespace kousen {
namespace {

using Ball = Metaballs::Ball;
using Kernel = Metaballs::Kernel;

TEST(Polynomial, FindsTheFirstCrossingOfAQuartic) {
  // (x − 1)(x − 2)(x − 3)(x − 4) = x⁴ − 10x³ + 35x² − 50x + 24
  Polynomial p;
  p.degree = 4;
  p.c = {24, -50, 35, -10, 1};
  EXPECT_NEAR(*firstCrossing(p, 0, 10), 1, 1e-14);
  EXPECT_NEAR(*firstCrossing(p, 1.5, 10), 2, 1e-14);
  EXPECT_FALSE(firstCrossing(p, 4.5, 10));
  EXPECT_NEAR(*firstCrossing(p, 0, 1), 1, 1e-14);  // a root at the upper end counts
  EXPECT_FALSE(firstCrossing(p, 1, 1.5));          // at the lower end it does not
}

TEST(Polynomial, CloseRootsAreNotSteppedOver) {
  // (x − 1)(x − 1 − 1e-5)·(x² + 1): two crossings 1e-5 apart, which a sampler would miss.
  const double a = 1, b = 1 + 1e-5;
  Polynomial p;
  p.degree = 4;
  // (x² − (a+b)x + ab)(x² + 1)
  p.c = {a * b, -(a + b), a * b + 1, -(a + b), 1};
  const auto r = firstCrossing(p, 0, 3);
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, a, 1e-10);  // the root's conditioning: |p'| ≈ 2e-5 there
}

// Random polynomials of degree 2 to 6 made from their roots (real ones, some double, and
// complex pairs), searched from 0: the first crossing is the least real root of odd
// multiplicity in (0, hi], whichever way it is isolated (most pieces are decided by their
// control points, the rest through the derivatives). A double root's coefficients, rounded,
// may part it into two roots a hair apart: a crossing found there is one of the rounded
// polynomial, and counts.
TEST(Polynomial, FirstCrossingIsTheLeastOddRootOnRandomPolynomials) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 3), im(0.2, 1);
  std::uniform_int_distribution<int> kind(0, 3);
  int found = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Polynomial p;
    p.degree = 0;
    p.c[0] = trial % 2 ? 1 : -2.5;
    std::vector<double> odd, twice;  // real roots of odd multiplicity, and double ones
    const auto times = [&](const std::array<double, 3>& q, int degree) {  // p ·= q
      Polynomial r;
      r.degree = p.degree + degree;
      for (int i = 0; i <= p.degree; ++i)
        for (int j = 0; j <= degree; ++j) r.c[i + j] += p.c[i] * q[j];
      p = r;
    };
    while (p.degree < 6) {
      const int k = kind(rng);
      if (k == 3 && p.degree <= 4) {  // a complex pair a ± bi: x² − 2a x + a² + b²
        const double a = u(rng), b = im(rng);
        times({a * a + b * b, -2 * a, 1}, 2);
      } else if (k == 2 && p.degree <= 4) {  // a double root: touched, not crossed
        const double r = u(rng);
        times({r * r, -2 * r, 1}, 2);
        twice.push_back(r);
      } else {
        const double r = u(rng);
        times({-r, 1, 0}, 1);
        odd.push_back(r);
      }
      if (p.degree >= 2 && kind(rng) == 0) break;
    }
    const double hi = 2.5;
    double want = kInfinity;
    for (double r : odd)
      if (r > 0 && r <= hi) want = std::min(want, r);
    // Roots close to each other or to a double root are ill-conditioned: skip those.
    std::sort(odd.begin(), odd.end());
    bool close = false;
    for (size_t i = 1; i < odd.size(); ++i) close |= odd[i] - odd[i - 1] < 1e-2;
    for (double r : twice) close |= std::abs(r - want) < 1e-2;
    if (close || std::abs(want) < 1e-3) continue;
    const auto got = firstCrossing(p, 0, hi);
    if (got && std::any_of(twice.begin(), twice.end(),
                           [&](double r) { return std::abs(*got - r) < 1e-3 && r < want; }))
      continue;  // a double root parted by rounding
    if (want == kInfinity) {
      EXPECT_FALSE(got) << "trial " << trial << " found " << *got;
      continue;
    }
    ASSERT_TRUE(got) << "trial " << trial << " missed " << want;
    EXPECT_NEAR(*got, want, 1e-8 * (1 + want)) << "trial " << trial;
    ++found;
  }
  EXPECT_GT(found, 5000);
}

// The radius where one ball's field equals T: f(y) = T/s with y = r²/R².
double effectiveRadius(const Ball& b, double T, Kernel k) {
  if (k == Kernel::kQuartic) return b.radius * std::sqrt(1 - std::sqrt(T / b.strength));
  double lo = 0, hi = 1;  // Wyvill's f decreases monotonically on [0, 1]
  for (int i = 0; i < 200; ++i) {
    const double y = 0.5 * (lo + hi);
    const double f = 1 - 22.0 / 9 * y + 17.0 / 9 * y * y - 4.0 / 9 * y * y * y;
    (f * b.strength > T ? lo : hi) = y;
  }
  return b.radius * std::sqrt(0.5 * (lo + hi));
}

class SingleBall : public ::testing::TestWithParam<Kernel> {};

TEST_P(SingleBall, IsExactlyASphere) {
  const Ball ball{{0.3f, -0.2f, 0.1f}, 2.0f, 1.5f};
  const float T = 0.4f;
  const Metaballs blob({ball}, T, GetParam());
  const Sphere sphere(ball.center, float(effectiveRadius(ball, T, GetParam())));
  std::mt19937 rng(5);
  std::normal_distribution<float> g;
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 o = ball.center + normalize(Vec3{g(rng), g(rng), g(rng)}) * 6.0f;
    const Vec3 target = ball.center + Vec3{u(rng), u(rng), u(rng)};
    const Ray ray{o, target - o};
    const auto a = blob.intersect(ray), b = sphere.intersect(ray);
    // Rays within 1e-5 of tangency may go either way.
    const Vec3 f = o - ball.center;
    const float lineDist = length(f - ray.d * (dot(f, ray.d) / dot(ray.d, ray.d)));
    if (std::abs(lineDist - sphere.radius()) < 1e-5f * sphere.radius()) continue;
    ASSERT_EQ(bool(a), bool(b)) << "ray " << i;
    if (!a) continue;
    ++hits;
    EXPECT_NEAR(a->t, b->t, 1e-5f * b->t) << "ray " << i;
    const Vec3 na = blob.surface(ray, *a, true).ng, nb = sphere.surface(ray, *b, true).ng;
    EXPECT_NEAR(dot(na, nb), 1, 1e-5) << "ray " << i;
  }
  EXPECT_GT(hits, 5000);
}

TEST_P(SingleBall, RayFromInsideExitsAtTheSurface) {
  const Ball ball{{1, 2, 3}, 1.5f, 2.0f};
  const Metaballs blob({ball}, 0.5f, GetParam());
  const double r = effectiveRadius(ball, 0.5, GetParam());
  for (const Vec3 d : {Vec3{1, 0, 0}, Vec3{0, -1, 0}, normalize(Vec3{1, 1, 1})}) {
    const auto h = blob.intersect({ball.center, d});
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, r, 1e-5 * r);
    EXPECT_GT(dot(blob.surface({ball.center, d}, *h, true).ng, d), 0.999f);  // outward
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, SingleBall, ::testing::Values(Kernel::kQuartic, Kernel::kWyvill));

TEST(Metaballs, TwoBallsMergeWhenCloseAndSeparateWhenFar) {
  // Balls at x = ±h, R = 1, s = 1, T = 0.5: on the y axis F = 2(1 − h² − y²)², so they merge
  // exactly when h < √0.5, and the ray up the y axis meets the neck at y = −√(0.5 − h²).
  for (double h : {0.3, 0.6, 0.7, 0.707, 0.708, 0.75, 0.9}) {
    const Metaballs blob({{{float(-h), 0, 0}, 1, 1}, {{float(h), 0, 0}, 1, 1}}, 0.5f,
                         Kernel::kQuartic);
    const Ray ray{{0, -5, 0}, {0, 1, 0}};
    const auto hit = blob.intersect(ray);
    const double hf = double(float(h));
    EXPECT_EQ(bool(hit), hf * hf < 0.5) << "h = " << h;
    if (hit) {
      EXPECT_NEAR(hit->t, 5 - std::sqrt(0.5 - hf * hf), 1e-5) << "h = " << h;
    }
  }
}

TEST(Metaballs, NegativeBallsCarveHoles) {
  // A positive ball at the origin (R 2) and a negative one at x = 1.5 (R 1, s −1), T = 0.3,
  // looked at along −x: without the negative ball the surface is at x = 2·√(1 − √0.3); with
  // it, the field along the axis is (1 − x²/4)² − (1 − (x − 1.5)²)², and the hole pushes the
  // first crossing inwards.
  const float T = 0.3f;
  const Ray ray{{5, 0, 0}, {-1, 0, 0}};
  const Metaballs solid({{{0, 0, 0}, 2, 1}}, T, Kernel::kQuartic);
  const Metaballs carved({{{0, 0, 0}, 2, 1}, {{1.5f, 0, 0}, 1, -1}}, T, Kernel::kQuartic);
  auto axisField = [](double x) {
    const double a = 1 - x * x / 4, b = std::abs(x - 1.5) < 1 ? 1 - (x - 1.5) * (x - 1.5) : 0;
    return (std::abs(x) < 2 ? a * a : 0) - b * b;
  };
  double hi = 5, lo = 5;  // march in from x = 5 in small steps, then bisect
  while (axisField(lo) < T) hi = lo, lo -= 1e-4;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (axisField(mid) < T ? hi : lo) = mid;
  }
  const auto s = solid.intersect(ray), c = carved.intersect(ray);
  ASSERT_TRUE(s && c);
  EXPECT_NEAR(s->t, 5 - 2 * std::sqrt(1 - std::sqrt(0.3)), 1e-5);
  EXPECT_NEAR(c->t, 5 - lo, 1e-5);
  EXPECT_GT(c->t, s->t + 0.4f);
}

// Reference: the field summed directly in double; the first crossing found by dense sampling
// of the ray's span through the influence spheres, then bisection.
struct Reference {
  std::vector<Ball> balls;
  double T;

  double field(const double p[3]) const {
    double sum = 0;
    for (const Ball& b : balls) {
      const double dx = p[0] - b.center.x, dy = p[1] - b.center.y, dz = p[2] - b.center.z;
      const double y = (dx * dx + dy * dy + dz * dz) / (double(b.radius) * b.radius);
      if (y < 1) sum += b.strength * (1 - y) * (1 - y);
    }
    return sum - T;
  }
  // Only the balls whose influence sphere the ray's line passes through (plain geometry).
  Reference near(const Ray& r) const {
    Reference out{{}, T};
    for (const Ball& b : balls) {
      const Vec3 f = r.o - b.center;
      if (length(f - r.d * (dot(f, r.d) / dot(r.d, r.d))) < b.radius * 1.001f)
        out.balls.push_back(b);
    }
    return out;
  }
  std::optional<double> firstHit(const Ray& r, int samples) const {
    auto at = [&](double t) {
      const double p[3] = {r.o.x + t * double(r.d.x), r.o.y + t * double(r.d.y),
                           r.o.z + t * double(r.d.z)};
      return field(p);
    };
    const double tEnd = 20;  // all balls lie within reach of every test ray by then
    double prevT = 0, prev = at(0);
    for (int i = 1; i <= samples; ++i) {
      const double t = tEnd * i / samples, v = at(t);
      if ((prev < 0) != (v < 0)) {
        double lo = prevT, hi = t;
        for (int k = 0; k < 100; ++k) {
          const double mid = 0.5 * (lo + hi);
          ((at(mid) < 0) == (prev < 0) ? lo : hi) = mid;
        }
        return 0.5 * (lo + hi);
      }
      prevT = t, prev = v;
    }
    return std::nullopt;
  }
};

TEST(Metaballs, AgreesWithABruteForceReferenceOnHundredThousandRays) {
  // Balls arranged to make thin necks (pairs just inside the merge distance), a negative ball,
  // and rays of three kinds: aimed at the blob, grazing the necks, and random.
  const std::vector<Ball> balls = {{{-1.2f, 0, 0}, 1, 1},
                                   {{0.21f, 0, 0}, 1, 1},  // neck: h = 0.705 < √0.5
                                   {{1.5f, 0.5f, 0.2f}, 0.8f, 1},
                                   {{0, 1.2f, 0.3f}, 0.9f, 0.9f},
                                   {{-0.5f, 0.3f, 0.8f}, 0.6f, -0.7f},
                                   {{0.3f, -1.3f, -0.4f}, 1.1f, 1.2f}};
  const float T = 0.5f;
  const Metaballs blob(balls, T, Kernel::kQuartic);
  const Reference ref{balls, T};
  std::mt19937 rng(9);
  std::normal_distribution<float> g;
  std::uniform_real_distribution<float> u(-1, 1);
  const int rays = 100000;
  int disagreements = 0, hits = 0;
  for (int i = 0; i < rays; ++i) {
    const Vec3 o = normalize(Vec3{g(rng), g(rng), g(rng)}) * 6.0f;
    Vec3 target;
    switch (i % 3) {
      case 0:
        target = Vec3{u(rng) * 2, u(rng) * 2, u(rng) * 1.5f};
        break;
      case 1:
        target = Vec3{-0.495f + u(rng) * 0.05f, u(rng) * 0.2f, u(rng) * 0.2f};
        break;  // neck
      default:
        target = o + Vec3{g(rng), g(rng), g(rng)};
        break;
    }
    const Ray ray{o, normalize(target - o)};
    const auto got = blob.intersect(ray);
    hits += bool(got);
    auto agrees = [&](const std::optional<double>& want) {
      if (bool(want) != bool(got)) return false;
      return !want || std::abs(*want - got->t) < 1e-4;
    };
    // Dense sampling first; a disagreement is re-checked 256 times denser before it counts,
    // since sampling itself can step over a thin neck.
    const Reference local = ref.near(ray);
    if (!agrees(local.firstHit(ray, 2048)) && !agrees(local.firstHit(ray, 2048 * 256)))
      ++disagreements;
  }
  EXPECT_GT(hits, rays / 4);
  EXPECT_LE(disagreements, rays / 100000) << disagreements << " of " << rays;
}

TEST(Metaballs, ALargeGroupAgreesWithItsOwnField) {
  // 10,000 small balls in a slab: the BVH over the balls must not lose any of them.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-10, 10), z(-0.5f, 0.5f);
  std::vector<Ball> balls;
  for (int i = 0; i < 10000; ++i) balls.push_back({{u(rng), u(rng), z(rng)}, 0.35f, 1});
  const Metaballs blob(balls, 0.4f, Kernel::kQuartic);
  const Reference ref{balls, 0.4};
  int hits = 0;
  for (int i = 0; i < 300; ++i) {
    const Ray ray{{u(rng), u(rng), 5}, normalize(Vec3{u(rng) * 0.05f, u(rng) * 0.05f, -1})};
    const auto got = blob.intersect(ray);
    const auto want = ref.near(ray).firstHit(ray, 20000);
    ASSERT_EQ(bool(got), bool(want)) << "ray " << i;
    if (got) {
      ++hits;
      EXPECT_NEAR(got->t, *want, 1e-4);
      EXPECT_NEAR(blob.field(ray.at(got->t)), 0.4, 1e-3);
    }
  }
  EXPECT_GT(hits, 30);
}

// The group's own BVH over its balls against a loop over all of them: along a ray only the
// balls whose spheres of influence it crosses contribute, so a group made of just those
// (found by brute force) must give the same first crossing. A ball the BVH lost, or a subtree
// it skipped, changes the answer. Rays in every direction, from inside the cloud and outside,
// half of them segments (as shadow rays are).
TEST(Metaballs, ALargeGroupAnswersLikeTheBallsTheRayMeets) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-8, 8), radius(0.3f, 0.9f), strength(0.5f, 1.5f);
  std::normal_distribution<float> g;
  std::vector<Ball> balls;
  for (int i = 0; i < 3000; ++i)
    balls.push_back({{u(rng), u(rng) * 0.5f, u(rng)}, radius(rng), i % 10 ? strength(rng) : -0.5f});
  const Metaballs blob(balls, 0.5f, Kernel::kWyvill);
  int hits = 0, segments = 0, compared = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 o =
        i % 2 ? Vec3{u(rng), u(rng), u(rng)} : normalize(Vec3{g(rng), g(rng), g(rng)}) * 14.0f;
    const Vec3 d = i % 2 ? Vec3{g(rng), g(rng), g(rng)} : Vec3{u(rng), u(rng) * 0.5f, u(rng)} - o;
    Ray ray{o, d};
    if (i % 4 < 2) ray.tMax = std::abs(u(rng)) / length(d), ++segments;
    std::vector<Ball> met;
    for (const Ball& b : balls) {
      // The ray's closest approach to the centre, within the segment, inside the radius.
      const float t = std::clamp(dot(b.center - ray.o, ray.d) / dot(ray.d, ray.d), 0.0f,
                                 std::min(ray.tMax, 1e30f));
      if (length(ray.at(t) - b.center) < b.radius * 1.0001f) met.push_back(b);
    }
    const auto got = blob.intersect(ray);
    if (met.empty()) {
      EXPECT_FALSE(got) << "ray " << i << " meets no ball";
      continue;
    }
    ++compared;
    const auto want = Metaballs(met, 0.5f, Kernel::kWyvill).intersect(ray);
    ASSERT_EQ(bool(got), bool(want)) << "ray " << i << " (" << met.size() << " balls met)";
    if (got) {
      ++hits;
      EXPECT_NEAR(got->t, want->t, 1e-5f * std::max(1.0f, want->t)) << "ray " << i;
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(hits, 300);
  EXPECT_GT(segments, 900);
}

TEST(Metaballs, GlassBallRendersLikeTheGlassSphereItIs) {
  // Refraction into and out of a one-ball group, shadows from it and reflections on it: the
  // image must be that of the equivalent sphere (radius R·√(1 − √(T/s))).
  const double r = 1.6 * std::sqrt(1 - std::sqrt(0.4));
  const std::string common = R"({
    "camera": {"eye": [0, 0.5, 5], "look_at": [0, 0, 0], "fov": 35},
    "image": {"width": 48, "height": 36}, "render": {"max_depth": 10},
    "background": [0.2, 0.3, 0.5], "ambient": 0.2,
    "lights": [{"type": "point", "position": [3, 5, 4], "intensity": 0.8}],
    "materials": {"glass": {"diffuse": 0, "specular": 0.5, "shininess": 200, "reflect": 0.1,
                            "transmit": 0.9, "ior": 1.5}},
    "objects": [
      {"type": "plane", "point": [0, -1.2, 0], "normal": [0, 1, 0], "material": {"diffuse": [0.8, 0.6, 0.3]}},
      {"type": "sphere", "center": [1.5, 0, -3], "radius": 1, "material": {"diffuse": [0.9, 0.1, 0.1]}},)";
  const Image sphere =
      test::renderWhitted(
          test::sceneFromJson(common + R"({"type": "sphere", "center": [0, 0, 0], "radius": )" +
                              std::to_string(r) + R"(, "material": "glass"}]})"))
          .image;
  const Image blob =
      test::renderWhitted(
          test::sceneFromJson(common +
                              R"({"type": "metaballs", "threshold": 0.4, "material": "glass",
                   "balls": [{"center": [0, 0, 0], "radius": 1.6, "strength": 1}]}]})"))
          .image;
  int differ = 0;
  for (size_t i = 0; i < sphere.pixels.size(); ++i)
    differ += maxComponent(abs(sphere.pixels[i] - blob.pixels[i])) > 1e-3f;
  EXPECT_LE(differ, 2) << "of " << sphere.pixels.size() << " pixels";
}

}  // namespace
}  // namespace kousen
