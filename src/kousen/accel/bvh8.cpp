// Traversing the eight-wide tree: a closest-hit and an any-hit walk over its nodes, each with
// the triangle packets of a mesh's tree or the mixed leaves of a scene's.

#include "kousen/accel/bvh8.h"

#include <cmath>
#include <new>

#ifdef __SSE__
#include <immintrin.h>
#endif

// Without AVX, GCC and Clang warn that returning 32-byte vectors by value changes the ABI; these
// helpers are internal to this file, so there is no ABI to keep.
#if defined(__GNUC__)  // GCC and Clang
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace kousen {

namespace {

using V8 = Bvh8::V8;
using M8 = Bvh8::M8;
using V4 = Bvh8::V4;
using M4 = Bvh8::M4;

inline V8 splat8(float v) { return V8{v, v, v, v, v, v, v, v}; }

inline int bits(const M8& m) {
#ifdef __AVX__
  return _mm256_movemask_ps(__m256(m));
#else
  int b = 0;
  for (int i = 0; i < 8; ++i) b |= (m[i] & 1) << i;
  return b;
#endif
}

inline int bits(M4 m) {
#ifdef __SSE__
  return _mm_movemask_ps(__m128(m));
#else
  return (m[0] & 1) | (m[1] & 2) | (m[2] & 4) | (m[3] & 8);
#endif
}

// The slab test of one ray against a node's eight boxes, each plane's distance computed as
// (p − o)·(1/d). A box the ray touches must never be culled, so the test errs outwards, and
// relative to the distance itself: 1/d is rounded down by a few ulps for the near planes and up
// for the far ones, more than the roundings of p − o, of 1/d and of the product can take back.
// The sign of a distance is then exact, so a box behind the origin, even by a hair, is culled:
// the box of the surface a bounce leaves from, whenever that surface lies on the box's face (a
// floor, a wall, a roof). An absolute bound on the rounding (a few ulps of the scene's size)
// would enter it and test its triangles on every bounce.
// A zero direction component gives 1/d = ±∞: a plane the origin is not on gives ±∞, as for a
// parallel ray, and one it is on gives NaN, which the comparisons below ignore (the ray stays
// on that plane, inside the closed slab).
struct BoxRay {
  V8 origin[3], nearInvD[3], farInvD[3];
  int nearPlane[3], farPlane[3];

  BoxRay(const Ray& r, const V4& inv) {
    const V4 nearInv = inv * splat4(1 - 12 * kMachineEpsilon);
    const V4 farInv = inv * splat4(1 + 12 * kMachineEpsilon);
    for (int a = 0; a < 3; ++a) {
      origin[a] = splat8(r.o[a]);
      nearInvD[a] = splat8(nearInv[a]);
      farInvD[a] = splat8(farInv[a]);
      const bool negative = std::signbit(inv[a]);
      nearPlane[a] = a + 3 * negative;
      farPlane[a] = a + 3 * !negative;
    }
  }

  struct Entered {
    V8 entry, exit;  // where the ray enters and leaves each child's box
    int mask;        // the children it enters, by slot
  };
  Entered enter(const Bvh8::Node& n, float tMax) const {
    V8 enter = splat8(0), exit = splat8(tMax);
    for (int a = 0; a < 3; ++a) {
      const V8 tNear = (n.bounds[nearPlane[a]] - origin[a]) * nearInvD[a];
      const V8 tFar = (n.bounds[farPlane[a]] - origin[a]) * farInvD[a];
      enter = tNear > enter ? tNear : enter;
      exit = tFar < exit ? tFar : exit;
    }
    return {enter, exit, bits(enter <= exit)};
  }
};

// The ray in its own frame (Woop, Benthin & Wald 2013): kz is the axis of the direction's
// largest component, and the shear takes the direction to (0, 0, 1).
struct ShearedRay {
  int kx, ky, kz;
  V4 ox, oy, oz, dx, dy, dz;  // the origin's and direction's coordinates on axes kx, ky, kz
  V4 sx, sy, sz;              // the shear

  ShearedRay(const Ray& r, const V4& inv) {
    // In arithmetic and indexed loads rather than branches, which would be as unpredictable as
    // the directions (Vec3's operator[] compiles to a choice, and the compiler made the choice of
    // axes a branch with a copy of the setup for each).
    const Vec3 a = abs(r.d);
    const int yOverX = a.y > a.x, zLargest = a.z > std::max(a.x, a.y);
    static constexpr int kNext[3] = {1, 2, 0};
    kz = yOverX + zLargest * (2 - yOverX);
    kx = kNext[kz];
    ky = kNext[kx];
    const float o[3] = {r.o.x, r.o.y, r.o.z}, d[3] = {r.d.x, r.d.y, r.d.z};
    const float invZ = inv[kz];
    sx = splat4(d[kx] * invZ);
    sy = splat4(d[ky] * invZ);
    sz = splat4(invZ);
    ox = splat4(o[kx]);
    oy = splat4(o[ky]);
    oz = splat4(o[kz]);
    dx = splat4(d[kx]);
    dy = splat4(d[ky]);
    dz = splat4(d[kz]);
  }
};

// 1/d for the three axes in one division (±∞ for a zero component: see BoxRay).
inline V4 reciprocals(const Vec3& d) { return splat4(1) / V4{d.x, d.y, d.z, 1}; }

// The hits of a packet: t, and the edge functions of vertices 1 and 2 with their sum, whose
// quotients are the barycentrics (divided only for the closest hit, at the end).
struct Lanes {
  V4 t, e1, e2, det;
  int valid;
};

// The t of a lane's plane in double, if it is positive beyond the double computation's
// rounding (the same bounds as the float ones, with double's epsilon), else 0.
float positiveDistance(const Bvh8::Packet& p, int lane, const ShearedRay& r) {
  const int axis[3] = {r.kx, r.ky, r.kz};
  const double o[3] = {r.ox[0], r.oy[0], r.oz[0]}, d[3] = {r.dx[0], r.dy[0], r.dz[0]};
  double e1[3]{}, e2[3]{}, c[3]{};
  for (int a = 0; a < 3; ++a) {
    const double v0 = p.p[0][axis[a]][lane];
    e1[a] = p.p[1][axis[a]][lane] - v0, e2[a] = p.p[2][axis[a]][lane] - v0, c[a] = v0 - o[a];
  }
  double n[3]{}, bound[3]{};
  for (int a = 0; a < 3; ++a) {
    const int i = (a + 1) % 3, j = (a + 2) % 3;
    n[a] = e1[i] * e2[j] - e1[j] * e2[i];
    bound[a] = std::abs(e1[i] * e2[j]) + std::abs(e1[j] * e2[i]);
  }
  double num = 0, den = 0, numError = 0, denError = 0;
  for (int a = 0; a < 3; ++a) {
    num += n[a] * c[a], den += n[a] * d[a];
    numError += bound[a] * std::abs(c[a]), denError += bound[a] * std::abs(d[a]);
  }
  constexpr double kGamma = 20 * 0x1p-53;  // γ(10) in double, with room
  if (!(std::abs(num) > kGamma * numError && std::abs(den) > kGamma * denError)) return 0;
  return num / den > 0 ? float(num / den) : 0;
}

// Four triangles against the ray, lane by lane; `valid` has a bit for each hit in (0, tMax).
[[gnu::always_inline]] inline Lanes intersectPacket(const Bvh8::Packet& p, const ShearedRay& r,
                                                    float tMax) {
  V4 x[3], y[3], dz[3];
  for (int k = 0; k < 3; ++k) {
    dz[k] = p.p[k][r.kz] - r.oz;
    x[k] = (p.p[k][r.kx] - r.ox) - r.sx * dz[k];
    y[k] = (p.p[k][r.ky] - r.oy) - r.sy * dz[k];
  }
  // Edge functions: e[k] is the (scaled) barycentric coordinate of vertex k. A shared edge gives
  // exactly opposite values in its two triangles, and a non-zero value has the exact sign.
  V4 e[3] = {x[2] * y[1] - y[2] * x[1], x[0] * y[2] - y[0] * x[2], x[1] * y[0] - y[1] * x[0]};
  auto inside = [&] {
    return ((e[0] >= 0) & (e[1] >= 0) & (e[2] >= 0)) | ((e[0] <= 0) & (e[1] <= 0) & (e[2] <= 0));
  };
  int valid = bits(inside());
  if (!valid) return {V4{}, V4{}, V4{}, V4{}, 0};
  // A zero may be the rounding of a product difference: decide those lanes exactly.
  if (const int zero = valid & bits((e[0] == 0) | (e[1] == 0) | (e[2] == 0))) {
    for (int m = zero; m; m &= m - 1) {
      const int l = __builtin_ctz(m);
      for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        e[k][l] = float(double(x[j][l]) * y[i][l] - double(y[j][l]) * x[i][l]);
      }
    }
    valid = bits(inside());
    if (!valid) return {V4{}, V4{}, V4{}, V4{}, 0};
  }
  const V4 det = e[0] + e[1] + e[2];
  // t from the plane: (p0 − o)·N / (d·N) with N = (p1 − p0) × (p2 − p0). This rounds relative
  // to the distance to the plane; t from the sheared depths would round relative to the
  // vertices' depths, a thousand times t for a ray starting near a large triangle.
  const V4 e1[3] = {p.p[1][r.kx] - p.p[0][r.kx], p.p[1][r.ky] - p.p[0][r.ky],
                    p.p[1][r.kz] - p.p[0][r.kz]};
  const V4 e2[3] = {p.p[2][r.kx] - p.p[0][r.kx], p.p[2][r.ky] - p.p[0][r.ky],
                    p.p[2][r.kz] - p.p[0][r.kz]};
  const V4 products[6] = {e1[1] * e2[2], e1[2] * e2[1], e1[2] * e2[0],
                          e1[0] * e2[2], e1[0] * e2[1], e1[1] * e2[0]};
  const V4 n[3] = {products[0] - products[1], products[2] - products[3], products[4] - products[5]};
  const V4 c[3] = {p.p[0][r.kx] - r.ox, p.p[0][r.ky] - r.oy, dz[0]};
  const V4 num = n[0] * c[0] + n[1] * c[1] + n[2] * c[2];
  const V4 den = n[0] * r.dx + n[1] * r.dy + n[2] * r.dz;
  // The ray's own surface (or one behind it) is rejected by a bound on the rounding rather
  // than a margin: counting every input rounding and operation, num and den are within
  // γ(10)·Σ N_a|c_a| and γ(10)·Σ N_a|d_a| of their exact values, N_a bounding |n_a| (the sum
  // of its two products' magnitudes). Both beyond their bounds with the same sign: the exact t
  // is positive. Lanes the float bounds cannot decide (a ray starting on or very near the
  // triangle, or a long sliver, where N_a ≫ |n_a|) are decided in double. Unlike the sheared
  // form's bound (pbrt's), this never drops a real hit at a t well above the rounding.
  valid &= bits(det != 0);
  if (!valid) return {V4{}, V4{}, V4{}, V4{}, 0};
  const V4 bound[3] = {vabs(products[0]) + vabs(products[1]), vabs(products[2]) + vabs(products[3]),
                       vabs(products[4]) + vabs(products[5])};
  const V4 numError =
      splat4(gamma(10)) * (bound[0] * vabs(c[0]) + bound[1] * vabs(c[1]) + bound[2] * vabs(c[2]));
  const V4 denError =
      splat4(gamma(10)) * (bound[0] * vabs(r.dx) + bound[1] * vabs(r.dy) + bound[2] * vabs(r.dz));
  const int decided = valid & bits((vabs(num) > numError) & (vabs(den) > denError));
  const int ahead = bits((M4(num) ^ M4(den)) >= 0);
  V4 t = num / den;
  int hits = decided & ahead;
  for (int m = valid & ~decided; m; m &= m - 1) {
    const int l = __builtin_ctz(m);
    if (const float exact = positiveDistance(p, l, r); exact > 0) t[l] = exact, hits |= 1 << l;
  }
  hits &= bits(t < splat4(tMax));
  return {t, e[1], e[2], det, hits};
}

// The closest hit's t once more, in double: the float plane equation above can be off by a
// few ulps of the vertices' coordinates, which for a ray starting 1e-4 from a surface is 1e-4
// of t. Computed once a ray. `t` (the float answer, in (0, tMax)) stands if rounding the exact
// value would leave that interval.
float exactDistance(const Bvh8::Packet& p, int lane, const Ray& ray, float t) {
  double e1[3]{}, e2[3]{}, c[3]{};
  for (int a = 0; a < 3; ++a) {
    const double v0 = p.p[0][a][lane];
    e1[a] = p.p[1][a][lane] - v0, e2[a] = p.p[2][a][lane] - v0, c[a] = v0 - ray.o[a];
  }
  const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
  const float exact = float((n[0] * c[0] + n[1] * c[1] + n[2] * c[2]) /
                            (n[0] * ray.d.x + n[1] * ray.d.y + n[2] * ray.d.z));
  return exact > 0 && exact < ray.tMax ? exact : t;
}

// Seven entries a level at most, in a tree at most 100 levels deep (bvh_tree.cpp bounds the
// depth of the binary tree, and collapsing never deepens it).
constexpr int kStackSize = 7 * 100 + 1;

// An inner child is referred to by its byte offset in the node array over 8 (x86's largest
// address scale, Bvh8::kNodeScale), not by its index: its address is then one scaled add
// instead of a multiply by the node's size, which sat on the chain from one node's box test to
// the next node's loads.
inline const Bvh8::Node& nodeAt(const Bvh8::Node* nodes, int32_t ref) {
  return *reinterpret_cast<const Bvh8::Node*>(reinterpret_cast<const char*>(nodes) +
                                              size_t(uint32_t(ref)) * 8);
}

// Asks for the first four cache lines of a child's node (most of its 224 bytes) or of its first
// packet (`leafAddress` says where a leaf's packets are). Called for the children a closest-hit
// traversal puts on the stack: their lines then arrive while the nearer subtree is traversed.
// That pays where the tree is larger than the caches and costs nothing measurable where it
// fits; for any-hit rays it did not pay (docs/performance.md).
template <class LeafAddress>
inline void prefetch(const Bvh8::Node* nodes, const LeafAddress& leafAddress, int32_t ref) {
  const char* p =
      ref >= 0 ? reinterpret_cast<const char*>(&nodeAt(nodes, ref)) : leafAddress(uint32_t(~ref));
  for (int offset = 0; offset < 256; offset += 64) __builtin_prefetch(p + offset);
}

// A subtree on a traversal's stack, with the distance it is ordered by.
struct Entry {
  int32_t ref;
  float t;
};

// Goes on into one of a node's entered children (`mask`, not empty) and pushes the others, so
// that they pop in order of `t`: nearest first for a closest hit, with `t` where the ray enters
// each box (a popped subtree entered beyond the closest hit so far is skipped), and farthest
// first for any hit, with `t` where the ray leaves each box. A shadow ray starts on a surface,
// and the boxes nearest its origin hold that surface's own neighbourhood, which it leaves; the
// box reaching farthest along the ray is the likelier to hold a blocker, so it stops a shadow
// ray after fewer nodes than the stored order or the entry order would (figures in
// docs/performance.md, "Why the kernels are as they are").
template <bool kNearestFirst, class LeafAddress>
[[gnu::always_inline]] inline int32_t descend(const Bvh8::Node& n, const V8& t, int mask,
                                              Entry* stack, int& top, const Bvh8::Node* nodes,
                                              const LeafAddress& leafAddress) {
  const auto before = [](float a, float b) { return kNearestFirst ? a < b : a > b; };
  const auto prefetched = [&](const Entry& e) {  // for closest hits only: see prefetch()
    if constexpr (kNearestFirst) prefetch(nodes, leafAddress, e.ref);
    return e;
  };
  int i = __builtin_ctz(mask);
  mask &= mask - 1;
  // One or two (nine nodes in ten) take the same steps: a branch on how many were entered
  // mispredicted often. With one, `second` is the only child, the entry written above the top
  // (within the stack's bound, as any push) is not counted, and its prefetch is of the node
  // loaded next anyway. The choice between two is left to a branch: its prediction lets the
  // next node's loads start before the distances are compared, where a branch-free choice by
  // bit masks makes every ray wait for them.
  if (!(mask & (mask - 1))) {
    const int second = mask ? __builtin_ctz(mask) : i;
    const bool swap = before(t[second], t[i]);
    const int nextSlot = swap ? second : i, laterSlot = swap ? i : second;
    stack[top] = prefetched({n.child[laterSlot], t[laterSlot]});
    top += mask != 0;
    return n.child[nextSlot];
  }
  // Three or more (one node in ten): the first in order next, the second on top of the stack,
  // the rest beneath it as they come. That visits about as many nodes and packets as sorting
  // them all, without a sort's branch per comparison, which mispredicts.
  int best = i, runnerUp = __builtin_ctz(mask);
  mask &= mask - 1;
  if (before(t[runnerUp], t[best])) std::swap(best, runnerUp);
  for (; mask; mask &= mask - 1) {
    const int j = __builtin_ctz(mask);
    int pushed = j;
    if (before(t[j], t[runnerUp])) {
      pushed = runnerUp;
      if (before(t[j], t[best])) {
        runnerUp = best, best = j;
      } else {
        runnerUp = j;
      }
    }
    stack[top++] = prefetched({n.child[pushed], t[pushed]});
  }
  stack[top++] = prefetched({n.child[runnerUp], t[runnerUp]});
  return n.child[best];
}

// Sphere::intersect's terms that depend on the ray alone, in every lane.
struct SphereRay {
  V4 o[3], d[3], a, originMax;

  SphereRay(const Ray& r, const V4&) {
    for (int k = 0; k < 3; ++k) o[k] = splat4(r.o[k]), d[k] = splat4(r.d[k]);
    a = splat4(dot(r.d, r.d));
    originMax = splat4(maxComponent(abs(r.o)));
  }
};

inline V4 vsqrt(V4 v) {
#ifdef __SSE__
  return V4(_mm_sqrt_ps(__m128(v)));
#else
  return V4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
#endif
}

// Sphere::intersect on four spheres, operation for operation (the same roundings, so the same
// hits): their t in `t`, and a bit for each lane hit in (its error bound, tMax).
[[gnu::always_inline]] inline int intersectSpheres(const Bvh8::SpherePacket& p, const SphereRay& r,
                                                   float tMax, V4& t) {
  const V4 f[3] = {r.o[0] - p.center[0], r.o[1] - p.center[1], r.o[2] - p.center[2]};
  const V4 b = r.d[0] * f[0] + r.d[1] * f[1] + r.d[2] * f[2];
  const V4 lenF = vsqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  const V4 c = (lenF - p.radius) * (lenF + p.radius);
  const V4 along = b / r.a;
  const V4 l[3] = {f[0] - r.d[0] * along, f[1] - r.d[1] * along, f[2] - r.d[2] * along};
  const V4 l2 = l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
  // Most spheres of a leaf the ray enters it misses: a line farther from the centre than the
  // radius by more than the roundings of |l|² and r² can move makes √|l|² > r, a negative
  // discriminant below, without the roots' square roots and divisions. (NaN lanes, unused
  // ones, are let go here too.)
  if (!bits(l2 <= p.radius * p.radius * splat4(1 + 0x1p-18f))) return 0;
  const V4 lenL = vsqrt(l2);
  const V4 disc = r.a * (p.radius - lenL) * (p.radius + lenL);
  const M4 sign = M4(splat4(-0.0f));
  const V4 q = -b - V4((M4(vsqrt(disc)) & ~sign) | (M4(b) & sign));  // −B − copysign(√disc, B)
  const V4 t0 = c / q, t1 = q / r.a;
  const M4 swap = t0 > t1;
  const V4 nearT = swap ? t1 : t0, farT = swap ? t0 : t1;
  const V4 scale = lenF + r.originMax + p.centerMax;
  const V4 tError = splat4(gamma(8)) * (lenF + p.radius) * scale / vabs(q);
  t = nearT > tError ? nearT : farT;
  return bits(~(disc < 0) & (q != 0) & (t > tError) & (t < splat4(tMax)));
}

// The closest-hit walk: on into the nearest entered child, the others stacked nearest on top;
// a popped subtree entered beyond the closest hit so far is skipped. `leaf(code, tMax)` tests a
// leaf, lowering tMax to every nearer hit it finds.
template <class Leaf, class LeafAddress>
[[gnu::always_inline]] inline void closestWalk(const Bvh8::Node* nodes, const BoxRay& box,
                                               float& tMax, const Leaf& leaf,
                                               const LeafAddress& leafAddress) {
  Entry stack[kStackSize];
  int top = 0;
  int32_t ref = 0;
  while (true) {
    if (ref >= 0) {
      const Bvh8::Node& n = nodeAt(nodes, ref);
      const BoxRay::Entered entered = box.enter(n, tMax);
      if (const int mask = entered.mask) {
        ref = descend<true>(n, entered.entry, mask, stack, top, nodes, leafAddress);
        continue;
      }
    } else {
      leaf(uint32_t(~ref), tMax);
    }
    // Pop the nearest subtree still in front of the closest hit so far.
    do {
      if (top == 0) return;
      --top;
    } while (stack[top].t > tMax);
    ref = stack[top].ref;
  }
}

// The any-hit walk, farthest-reaching child first (see descend); stops at the first leaf for
// which `leaf(code)` finds something.
template <class Leaf>
[[gnu::always_inline]] inline bool anyWalk(const Bvh8::Node* nodes, const BoxRay& box, float tMax,
                                           const Leaf& leaf) {
  Entry stack[kStackSize];
  int top = 0;
  int32_t ref = 0;
  const auto noAddress = [](uint32_t) -> const char* { return nullptr; };  // no prefetching
  while (true) {
    if (ref >= 0) {
      const Bvh8::Node& n = nodeAt(nodes, ref);
      const BoxRay::Entered entered = box.enter(n, tMax);
      if (const int mask = entered.mask) {
        ref = descend<false>(n, entered.exit, mask, stack, top, nodes, noAddress);
        continue;
      }
    } else if (leaf(uint32_t(~ref))) {
      return true;
    }
    if (top == 0) return false;
    ref = stack[--top].ref;
  }
}

// A ray's setup for one kind of leaf (ShearedRay, SphereRay), made when the walk first reaches
// such a leaf: in a scene's tree many rays meet no triangle, or no sphere, at all.
template <class Setup>
class OnFirstUse {
 public:
  OnFirstUse(const Ray& ray, const V4& inv) : ray_(ray), inv_(inv) {}
  const Setup& get() {
    if (!made_) new (&storage_) Setup(ray_, inv_), made_ = true;
    return *std::launder(reinterpret_cast<const Setup*>(&storage_));
  }

 private:
  const Ray& ray_;
  const V4& inv_;
  alignas(Setup) unsigned char storage_[sizeof(Setup)];
  bool made_ = false;
};

uint32_t first(uint32_t code) { return code >> 6; }
Bvh8::Kind kind(uint32_t code) { return Bvh8::Kind((code >> 4) & 3); }
uint32_t count(uint32_t code) { return code & 15; }

// The closest triangle hit so far, in scalars (an optional rebuilt at every hit costs
// store-forwarding stalls on return): one was found when tMax has come down.
struct TriangleBest {
  float e1 = 0, e2 = 0, det = 1;
  const Bvh8::Packet* packet = nullptr;
  int lane = 0;

  // A leaf's triangle packets against the ray; true where one was nearer than tMax.
  [[gnu::always_inline]] bool test(const Bvh8::Packet* p, uint32_t n, const ShearedRay& sheared,
                                   float& tMax) {
    bool found = false;
    for (uint32_t k = 0; k < n; ++k) {
      const Lanes l = intersectPacket(p[k], sheared, tMax);
      for (int mask = l.valid; mask; mask &= mask - 1) {
        const int i = __builtin_ctz(mask);
        if (l.t[i] < tMax) {
          tMax = l.t[i];
          e1 = l.e1[i], e2 = l.e2[i], det = l.det[i];
          packet = p + k, lane = i;
          found = true;
        }
      }
    }
    return found;
  }
  ShapeHit hit(const Ray& ray, float t) const {
    return {exactDistance(*packet, lane, ray, t), e1 / det, e2 / det, packet->index[lane]};
  }
};

}  // namespace

std::optional<ShapeHit> Bvh8::intersect(const Ray& ray) const {
  if (nodes_.empty() || !isFinite(ray.o) || !isFinite(ray.d)) return std::nullopt;
  const V4 inv = reciprocals(ray.d);
  const BoxRay box(ray, inv);
  const ShearedRay sheared(ray, inv);
  const Packet* packets = packets_.data();
  float tMax = ray.tMax;
  TriangleBest best;
  closestWalk(
      nodes_.data(), box, tMax,
      [&](uint32_t code, float& t) { best.test(packets + first(code), count(code), sheared, t); },
      [&](uint32_t code) { return reinterpret_cast<const char*>(packets + first(code)); });
  if (!(tMax < ray.tMax)) return std::nullopt;
  return best.hit(ray, tMax);
}

bool Bvh8::occluded(const Ray& ray) const {
  if (nodes_.empty() || !isFinite(ray.o) || !isFinite(ray.d)) return false;
  const V4 inv = reciprocals(ray.d);
  const BoxRay box(ray, inv);
  const ShearedRay sheared(ray, inv);
  const Packet* packets = packets_.data();
  return anyWalk(nodes_.data(), box, ray.tMax, [&](uint32_t code) {
    const Packet* p = packets + first(code);
    for (uint32_t k = 0; k < count(code); ++k)
      if (intersectPacket(p[k], sheared, ray.tMax).valid) return true;
    return false;
  });
}

std::optional<Bvh8::ItemHit> Bvh8::intersectItems(const Ray& ray) const {
  if (nodes_.empty() || !isFinite(ray.o) || !isFinite(ray.d)) return std::nullopt;
  const V4 inv = reciprocals(ray.d);
  const BoxRay box(ray, inv);
  OnFirstUse<ShearedRay> sheared(ray, inv);
  OnFirstUse<SphereRay> sphereRay(ray, inv);
  const Packet* packets = packets_.data();
  const SpherePacket* spheres = spheres_.data();
  const ShapeEntry* shapes = shapes_.data();
  float tMax = ray.tMax;
  TriangleBest triangle;
  ItemHit best{{kInfinity}, Kind::kTriangle, 0};
  const auto leaf = [&](uint32_t code, float& t) {
    switch (kind(code)) {
      case Kind::kTriangle:
        if (triangle.test(packets + first(code), count(code), sheared.get(), t))
          best.kind = Kind::kTriangle;
        break;
      case Kind::kSphere:
        for (uint32_t k = 0; k < count(code); ++k) {
          const SpherePacket& p = spheres[first(code) + k];
          V4 lanes;
          for (int mask = intersectSpheres(p, sphereRay.get(), t, lanes); mask; mask &= mask - 1) {
            const int i = __builtin_ctz(mask);
            if (lanes[i] < t) t = lanes[i], best = {{t}, Kind::kSphere, p.index[i]};
          }
        }
        break;
      case Kind::kShape:
        for (uint32_t k = 0; k < count(code); ++k) {
          const ShapeEntry& e = shapes[first(code) + k];
          if (const auto h = e.shape->intersect({ray.o, ray.d, t, ray.time}))
            t = h->t, best = {*h, Kind::kShape, e.index};
        }
        break;
    }
  };
  const auto leafAddress = [&](uint32_t code) -> const char* {
    switch (kind(code)) {
      case Kind::kTriangle:
        return reinterpret_cast<const char*>(packets + first(code));
      case Kind::kSphere:
        return reinterpret_cast<const char*>(spheres + first(code));
      default:
        return reinterpret_cast<const char*>(shapes + first(code));
    }
  };
  closestWalk(nodes_.data(), box, tMax, leaf, leafAddress);
  if (!(tMax < ray.tMax)) return std::nullopt;
  if (best.kind == Kind::kTriangle) {
    const ShapeHit h = triangle.hit(ray, tMax);
    return ItemHit{h, Kind::kTriangle, h.index};
  }
  return best;
}

bool Bvh8::occludedItems(const Ray& ray) const {
  if (nodes_.empty() || !isFinite(ray.o) || !isFinite(ray.d)) return false;
  const V4 inv = reciprocals(ray.d);
  const BoxRay box(ray, inv);
  OnFirstUse<ShearedRay> sheared(ray, inv);
  OnFirstUse<SphereRay> sphereRay(ray, inv);
  return anyWalk(nodes_.data(), box, ray.tMax, [&](uint32_t code) {
    switch (kind(code)) {
      case Kind::kTriangle: {
        const Packet* p = packets_.data() + first(code);
        for (uint32_t k = 0; k < count(code); ++k)
          if (intersectPacket(p[k], sheared.get(), ray.tMax).valid) return true;
        return false;
      }
      case Kind::kSphere: {
        const SpherePacket* p = spheres_.data() + first(code);
        V4 t;
        for (uint32_t k = 0; k < count(code); ++k)
          if (intersectSpheres(p[k], sphereRay.get(), ray.tMax, t)) return true;
        return false;
      }
      default: {
        const ShapeEntry* e = shapes_.data() + first(code);
        for (uint32_t k = 0; k < count(code); ++k)
          if (e[k].shape->occluded(ray)) return true;
        return false;
      }
    }
  });
}

size_t Bvh8::memoryBytes() const {
  return nodes_.size() * sizeof(Node) + packets_.size() * sizeof(Packet) +
         spheres_.size() * sizeof(SpherePacket) + shapes_.size() * sizeof(ShapeEntry);
}

}  // namespace kousen
