#include "kousen/accel/bvh_tree.h"

#include <algorithm>
#include <array>
#include <bit>
#include <memory>
#include <stdexcept>

#include "kousen/util/parallel.h"

namespace kousen {

namespace {

constexpr int kBins = 16;
constexpr float kTraversalCost = 1.0f;  // relative to one test of an item (or packet)
// Below this depth SAH splits as it likes; deeper, splits are by count (depth then grows only
// by log2 of what is left), so the traversal stack can never overflow.
constexpr size_t kMaxSahDepth = 64;
// Subtrees of at least this many items are built concurrently (smaller ones are not worth a
// task). The tree is the same whatever the number of threads.
constexpr size_t kParallelItems = 16384;

float area(const Bounds3& b) {
  if (b.lo.x > b.hi.x) return 0;
  const Vec3 d = b.hi - b.lo;
  return 2 * (d.x * d.y + d.y * d.z + d.z * d.x);
}

Bounds3 merge(const Bounds3& a, const Bounds3& b) { return {min(a.lo, b.lo), max(a.hi, b.hi)}; }

}  // namespace

struct BvhTree::Item {
  Bounds3 bounds;
  Vec3 centroid;
  uint32_t index;
};

BvhTree::BvhTree(std::span<const Bounds3> boxes, const Options& options) : options_(options) {
  if (!std::has_single_bit(options.packet))
    throw std::invalid_argument("BvhTree: the packet size must be a power of two");
  if (boxes.empty()) return;
  // Raw storage, written by the workers side by side: a vector would first zero all of it on
  // one thread, and the first touch of the pages is what costs on these machines.
  const size_t n = boxes.size();
  const auto release = [n](Item* p) { HugePageAllocator<Item>().deallocate(p, n); };
  const std::unique_ptr<Item, decltype(release)> storage(HugePageAllocator<Item>().allocate(n),
                                                         release);
  const std::span<Item> items(storage.get(), n);
  parallelFor(n, 16384, 0, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i)
      new (&items[i]) Item{boxes[i], (boxes[i].lo + boxes[i].hi) * 0.5f, uint32_t(i)};
  });
  nodes_.reserve(2 * n);
  build(items, 0, n, 1, nodes_, stats_);
  order_.resize(n);
  parallelFor(n, 16384, 0, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) order_[i] = items[i].index;
  });
  const float rootArea = area(nodes_[0].bounds);
  for (const Node& n : nodes_) {
    const double rel = rootArea > 0 ? area(n.bounds) / rootArea : 1;
    stats_.sahCost += rel * (n.count ? double((n.count + options_.packet - 1) / options_.packet)
                                     : kTraversalCost);
  }
}

// Appends the subtree over items[begin, end) to `out`, whose indices are relative to its own
// start (a concurrently built second subtree has an array of its own, spliced in after).
uint32_t BvhTree::build(std::span<Item> items, size_t begin, size_t end, size_t depth,
                        Array<Node>& out, Stats& stats) const {
  stats.depth = std::max(stats.depth, depth);
  const uint32_t nodeIndex = uint32_t(out.size());
  out.push_back({});
  Bounds3 bounds, centroids;
  for (size_t i = begin; i < end; ++i) {
    bounds = merge(bounds, items[i].bounds);
    centroids.extend(items[i].centroid);
  }
  const size_t n = end - begin;
  auto makeLeaf = [&] {
    out[nodeIndex] = {bounds, uint32_t(begin), uint16_t(n), 0};
    ++stats.leaves;
    stats.maxLeafSize = std::max(stats.maxLeafSize, n);
    return nodeIndex;
  };
  if (n == 1) return makeLeaf();

  // A shift, not a division: this runs 90 times a node.
  const int shift = std::countr_zero(options_.packet);
  auto tests = [&](size_t items) {
    return float(uint32_t((items + options_.packet - 1) >> shift));
  };
  // Binned SAH over the centroid bounds on every axis.
  int bestAxis = -1, bestSplit = 0;
  float bestCost = kInfinity;
  const Vec3 extent = centroids.hi - centroids.lo;
  // One pass over the items bins them on all three axes (the items are the memory traffic).
  // A small node gets a bin per item: more would mostly sweep empty bins.
  const int bins = int(std::min<size_t>(kBins, n));
  std::array<std::array<Bounds3, kBins>, 3> binBounds;
  std::array<std::array<size_t, kBins>, 3> binCount{};
  Vec3 scale;
  for (int axis = 0; axis < 3; ++axis)
    scale[axis] = extent[axis] > 0 ? float(bins) / extent[axis] : 0;
  for (size_t i = begin; i < end; ++i) {
    const Item& it = items[i];
    for (int axis = 0; axis < 3; ++axis) {
      const int b = std::min(bins - 1, int((it.centroid[axis] - centroids.lo[axis]) * scale[axis]));
      binBounds[axis][b] = merge(binBounds[axis][b], it.bounds);
      ++binCount[axis][b];
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (!(extent[axis] > 0)) continue;
    std::array<float, kBins - 1> leftCost;
    Bounds3 acc;
    size_t count = 0;
    for (int b = 0; b < bins - 1; ++b) {
      acc = merge(acc, binBounds[axis][b]);
      count += binCount[axis][b];
      leftCost[b] = area(acc) * tests(count);
    }
    acc = {};
    count = 0;
    for (int b = bins - 1; b > 0; --b) {
      acc = merge(acc, binBounds[axis][b]);
      count += binCount[axis][b];
      const float cost = leftCost[b - 1] + area(acc) * tests(count);
      if (cost < bestCost) bestCost = cost, bestAxis = axis, bestSplit = b;
    }
  }

  size_t mid;
  if (bestAxis < 0 || depth >= kMaxSahDepth) {  // no SAH split (all centroids equal), or too deep
    if (n <= options_.maxLeaf) return makeLeaf();
    bestAxis = bestAxis < 0 ? 0 : bestAxis;
    mid = begin + n / 2;
    std::nth_element(
        items.begin() + begin, items.begin() + mid, items.begin() + end,
        [&](const Item& a, const Item& b) { return a.centroid[bestAxis] < b.centroid[bestAxis]; });
  } else {
    const float splitCost = kTraversalCost + bestCost / std::max(area(bounds), 1e-30f);
    if (n <= options_.maxLeaf && tests(n) <= splitCost) return makeLeaf();
    auto it = std::partition(items.begin() + begin, items.begin() + end, [&](const Item& item) {
      return std::min(bins - 1, int((item.centroid[bestAxis] - centroids.lo[bestAxis]) *
                                    scale[bestAxis])) < bestSplit;
    });
    mid = size_t(it - items.begin());
  }
  if (n < kParallelItems) {
    build(items, begin, mid, depth + 1, out, stats);
    const uint32_t second = build(items, mid, end, depth + 1, out, stats);
    out[nodeIndex] = {bounds, second, 0, uint8_t(bestAxis)};
    return nodeIndex;
  }
  // The two halves partition disjoint ranges of `items`: build them side by side, the first
  // straight into `out` (nothing else touches it meanwhile), the second into a vector of its
  // own, spliced in after (so each node is copied once per parallel level where it is second,
  // not at every level).
  Array<Node> right;
  Stats leftStats, rightStats;
  right.reserve(2 * (end - mid));
  parallelInvoke([&] { build(items, begin, mid, depth + 1, out, leftStats); },
                 [&] { build(items, mid, end, depth + 1, right, rightStats); });
  const uint32_t second = uint32_t(out.size());
  for (Node node : right) {
    if (!node.count) node.offset += second;  // an interior node's second child moves too
    out.push_back(node);
  }
  out[nodeIndex] = {bounds, second, 0, uint8_t(bestAxis)};
  for (const Stats& s : {leftStats, rightStats}) {
    stats.leaves += s.leaves;
    stats.maxLeafSize = std::max(stats.maxLeafSize, s.maxLeafSize);
    stats.depth = std::max(stats.depth, s.depth);
  }
  return nodeIndex;
}

}  // namespace kousen
