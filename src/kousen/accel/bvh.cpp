#include "kousen/accel/bvh.h"

#include <algorithm>
#include <array>
#include <chrono>

#include "kousen/math/float_bits.h"

namespace kousen {

namespace {

constexpr int kBins = 16;
constexpr size_t kMaxLeaf = 8;
constexpr float kTraversalCost = 1.0f;  // relative to one primitive test
constexpr int kStackSize = 128;
// Below this depth SAH splits as it likes; deeper, splits are by count (depth then grows only
// by log2 of what is left), so a traversal stack of kStackSize can never overflow.
constexpr size_t kMaxSahDepth = 64;

float area(const Bounds3& b) {
  if (b.lo.x > b.hi.x) return 0;
  const Vec3 d = b.hi - b.lo;
  return 2 * (d.x * d.y + d.y * d.z + d.z * d.x);
}

Bounds3 merge(const Bounds3& a, const Bounds3& b) { return {min(a.lo, b.lo), max(a.hi, b.hi)}; }

// Slab test: the entry distance if the ray crosses the box before tMax, else +inf.
inline float enterBox(const Bounds3& b, const Vec3& o, const Vec3& invD, float tMax) {
  const Vec3 t0 = (b.lo - o) * invD, t1 = (b.hi - o) * invD;
  const Vec3 tNear = min(t0, t1), tFar = max(t0, t1);
  const float enter = std::max(std::max(tNear.x, tNear.y), std::max(tNear.z, 0.0f));
  // Rounding in the slab distances can shave a hit at a box face: widen the exit slightly.
  const float exit =
      std::min(std::min(tFar.x, tFar.y), std::min(tFar.z, tMax)) * (1 + 2 * gamma(3));
  return enter <= exit ? enter : kInfinity;
}

}  // namespace

struct BvhAggregate::BuildItem {
  Bounds3 bounds;
  Vec3 centroid;
  uint32_t index;
};

BvhAggregate::BvhAggregate(std::vector<Primitive> primitives) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<BuildItem> items;
  std::vector<Primitive> bounded;
  for (const Primitive& p : primitives) {
    const Bounds3 b = p.shape->bounds();
    if (!b.isBounded()) {
      unbounded_.push_back(p);
      continue;
    }
    items.push_back({b, (b.lo + b.hi) * 0.5f, uint32_t(bounded.size())});
    bounded.push_back(p);
  }
  if (!items.empty()) {
    nodes_.reserve(2 * items.size());
    build(items, 0, items.size(), 1);
    bounded_.reserve(items.size());
    for (const BuildItem& it : items) bounded_.push_back(bounded[it.index]);
    // SAH cost of the finished tree, for reporting.
    const float rootArea = area(nodes_[0].bounds);
    double cost = 0;
    for (const Node& n : nodes_) {
      const double rel = rootArea > 0 ? area(n.bounds) / rootArea : 1;
      cost += rel * (n.count ? n.count : kTraversalCost);
    }
    stats_.sahCost = cost;
  }
  stats_.nodes = nodes_.size();
  stats_.buildSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

uint32_t BvhAggregate::build(std::vector<BuildItem>& items, size_t begin, size_t end,
                             size_t depth) {
  stats_.depth = std::max(stats_.depth, depth);
  const uint32_t nodeIndex = uint32_t(nodes_.size());
  nodes_.push_back({});
  Bounds3 bounds, centroids;
  for (size_t i = begin; i < end; ++i) {
    bounds = merge(bounds, items[i].bounds);
    centroids.extend(items[i].centroid);
  }
  const size_t n = end - begin;

  auto makeLeaf = [&] {
    nodes_[nodeIndex] = {bounds, uint32_t(begin), uint16_t(n), 0};
    ++stats_.leaves;
    stats_.maxLeafSize = std::max(stats_.maxLeafSize, n);
    return nodeIndex;
  };
  if (n == 1) return makeLeaf();

  // Binned SAH over the centroid bounds on every axis.
  int bestAxis = -1, bestSplit = 0;
  float bestCost = kInfinity;
  const Vec3 extent = centroids.hi - centroids.lo;
  for (int axis = 0; axis < 3; ++axis) {
    if (!(extent[axis] > 0)) continue;
    std::array<Bounds3, kBins> binBounds;
    std::array<size_t, kBins> binCount{};
    const float scale = kBins / extent[axis];
    auto binOf = [&](const BuildItem& it) {
      return std::min(kBins - 1, int((it.centroid[axis] - centroids.lo[axis]) * scale));
    };
    for (size_t i = begin; i < end; ++i) {
      const int b = binOf(items[i]);
      binBounds[b] = merge(binBounds[b], items[i].bounds);
      ++binCount[b];
    }
    std::array<float, kBins - 1> leftCost;
    Bounds3 acc;
    size_t count = 0;
    for (int b = 0; b < kBins - 1; ++b) {
      acc = merge(acc, binBounds[b]);
      count += binCount[b];
      leftCost[b] = area(acc) * float(count);
    }
    acc = {};
    count = 0;
    for (int b = kBins - 1; b > 0; --b) {
      acc = merge(acc, binBounds[b]);
      count += binCount[b];
      const float cost = leftCost[b - 1] + area(acc) * float(count);
      if (cost < bestCost) bestCost = cost, bestAxis = axis, bestSplit = b;
    }
  }

  const float leafCost = float(n);
  const float splitCost = kTraversalCost + bestCost / std::max(area(bounds), 1e-30f);
  size_t mid;
  if (bestAxis < 0 || depth >= kMaxSahDepth) {  // no SAH split (all centroids equal), or too deep
    if (n <= kMaxLeaf) return makeLeaf();
    bestAxis = bestAxis < 0 ? 0 : bestAxis;
    mid = begin + n / 2;
    std::nth_element(items.begin() + begin, items.begin() + mid, items.begin() + end,
                     [&](const BuildItem& a, const BuildItem& b) {
                       return a.centroid[bestAxis] < b.centroid[bestAxis];
                     });
  } else {
    if (n <= kMaxLeaf && leafCost <= splitCost) return makeLeaf();
    const float scale = kBins / extent[bestAxis];
    const float lo = centroids.lo[bestAxis];
    auto it =
        std::partition(items.begin() + begin, items.begin() + end, [&](const BuildItem& item) {
          return std::min(kBins - 1, int((item.centroid[bestAxis] - lo) * scale)) < bestSplit;
        });
    mid = size_t(it - items.begin());
    if (mid == begin || mid == end) mid = begin + n / 2;  // cannot happen with a real split
  }
  build(items, begin, mid, depth + 1);
  const uint32_t second = build(items, mid, end, depth + 1);
  nodes_[nodeIndex] = {bounds, second, 0, uint8_t(bestAxis)};
  return nodeIndex;
}

std::optional<Hit> BvhAggregate::intersect(const Ray& ray) const {
  Ray r = ray;
  Hit best;
  for (const Primitive& prim : unbounded_)
    if (auto h = prim.shape->intersect(r)) r.tMax = h->t, best = {*h, &prim};
  if (!nodes_.empty() && isFinite(ray.o) && isFinite(ray.d)) {
    const Vec3 invD{1 / r.d.x, 1 / r.d.y, 1 / r.d.z};
    const bool negative[3] = {r.d.x < 0, r.d.y < 0, r.d.z < 0};
    uint32_t stack[kStackSize];
    int top = 0;
    uint32_t node = 0;
    if (enterBox(nodes_[0].bounds, r.o, invD, r.tMax) == kInfinity)
      return best.primitive ? std::optional(best) : std::nullopt;
    while (true) {
      const Node& n = nodes_[node];
      if (n.count) {
        for (uint32_t i = n.offset; i < n.offset + n.count; ++i)
          if (auto h = bounded_[i].shape->intersect(r)) r.tMax = h->t, best = {*h, &bounded_[i]};
      } else {
        uint32_t first = node + 1, second = n.offset;
        if (negative[n.axis]) std::swap(first, second);
        const float t1 = enterBox(nodes_[first].bounds, r.o, invD, r.tMax);
        const float t2 = enterBox(nodes_[second].bounds, r.o, invD, r.tMax);
        if (t1 != kInfinity) {
          if (t2 != kInfinity) stack[top++] = second;
          node = first;
          continue;
        }
        if (t2 != kInfinity) {
          node = second;
          continue;
        }
      }
      // Pop until a node still in front of the closest hit.
      do {
        if (top == 0) return best.primitive ? std::optional(best) : std::nullopt;
        node = stack[--top];
      } while (enterBox(nodes_[node].bounds, r.o, invD, r.tMax) == kInfinity);
    }
  }
  if (!best.primitive) return std::nullopt;
  return best;
}

bool BvhAggregate::occluded(const Ray& ray) const {
  for (const Primitive& prim : unbounded_)
    if (prim.shape->intersect(ray)) return true;
  if (nodes_.empty() || !isFinite(ray.o) || !isFinite(ray.d)) return false;
  const Vec3 invD{1 / ray.d.x, 1 / ray.d.y, 1 / ray.d.z};
  uint32_t stack[kStackSize];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (enterBox(n.bounds, ray.o, invD, ray.tMax) == kInfinity) continue;
    if (n.count) {
      for (uint32_t i = n.offset; i < n.offset + n.count; ++i)
        if (bounded_[i].shape->intersect(ray)) return true;
    } else {
      stack[top++] = n.offset;
      stack[top++] = uint32_t(&n - nodes_.data()) + 1;
    }
  }
  return false;
}

}  // namespace kousen
