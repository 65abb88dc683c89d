#include "kousen/geometry/bvh_tree.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "kousen/math/lanes4.h"
#include "kousen/util/parallel.h"

namespace kousen {

namespace {

constexpr int kBins = 32;               // at most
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

// area() of the box lo..hi, in the same arithmetic (the SAH sees the same numbers).
float area(const Float4& lo, const Float4& hi) {
  if (lo[0] > hi[0]) return 0;
  const Float4 d = hi - lo;
  return 2 * (d[0] * d[1] + d[1] * d[2] + d[2] * d[0]);
}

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
  // The passes over the items (bounds, binning) take x, y, z as one four-lane vector: a box
  // merge is then two operations instead of six.
  Float4 lo = splat4(kInfinity), hi = splat4(-kInfinity), cLo = lo, cHi = hi;
  for (size_t i = begin; i < end; ++i) {
    const Item& it = items[i];
    lo = vmin(lo, lanes(it.bounds.lo)), hi = vmax(hi, lanes(it.bounds.hi));
    const Float4 c = lanes(it.centroid);
    cLo = vmin(cLo, c), cHi = vmax(cHi, c);
  }
  const Bounds3 bounds{xyz(lo), xyz(hi)}, centroids{xyz(cLo), xyz(cHi)};
  const size_t n = end - begin;
  const auto& kinds = options_.kinds;
  const bool mixed =
      !kinds.empty() &&
      std::any_of(items.begin() + begin + 1, items.begin() + end,
                  [&](const Item& it) { return kinds[it.index] != kinds[items[begin].index]; });
  auto children = [&](size_t mid, int axis, bool sahLeaf) {
    if (n < kParallelItems) {
      build(items, begin, mid, depth + 1, out, stats);
      const uint32_t second = build(items, mid, end, depth + 1, out, stats);
      out[nodeIndex] = {bounds, second, 0, uint8_t(axis), sahLeaf};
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
    out[nodeIndex] = {bounds, second, 0, uint8_t(axis), sahLeaf};
    for (const Stats& s : {leftStats, rightStats}) {
      stats.leaves += s.leaves;
      stats.maxLeafSize = std::max(stats.maxLeafSize, s.maxLeafSize);
      stats.depth = std::max(stats.depth, s.depth);
    }
    return nodeIndex;
  };
  // A leaf, or where it would mix kinds, the first item's kind and the rest apart.
  auto makeLeaf = [&] {
    if (mixed) {
      const uint8_t first = kinds[items[begin].index];
      const auto it = std::partition(items.begin() + begin, items.begin() + end,
                                     [&](const Item& item) { return kinds[item.index] == first; });
      return children(size_t(it - items.begin()), 0, false);
    }
    out[nodeIndex] = {bounds, uint32_t(begin), uint16_t(n), 0, false};
    ++stats.leaves;
    stats.maxLeafSize = std::max(stats.maxLeafSize, n);
    return nodeIndex;
  };
  // The SAH never splits a node that fits one packet: its cost as a leaf is one test, and a
  // split costs a traversal step more than that.
  if (n == 1 || (n <= options_.packet && n <= options_.maxLeaf)) return makeLeaf();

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
  // As many bins as Embree's builders use: 4 + n/20, up to 32. Large nodes, near the root where
  // a split matters most, get fine bins; small ones few, which mostly would sweep empty bins.
  const int bins = int(std::min<size_t>(kBins, 4 + n / 20));
  // Two sets of bins, for even and odd items, merged before the sweep: neighbouring items mostly
  // fall in the same bin, and one set would make each update wait for the one before.
  Float4 binLo[2][3][kBins], binHi[2][3][kBins];
  uint32_t binCount[2][3][kBins] = {};
  for (int set = 0; set < 2; ++set)
    for (int axis = 0; axis < 3; ++axis)
      for (int b = 0; b < bins; ++b)
        binLo[set][axis][b] = splat4(kInfinity), binHi[set][axis][b] = splat4(-kInfinity);
  Vec3 scale;
  // An extent so small (subnormal) that bins / extent overflows counts as flat: an infinite
  // scale would turn centroids into NaN bin numbers.
  for (int axis = 0; axis < 3; ++axis) {
    const float s = extent[axis] > 0 ? float(bins) / extent[axis] : 0;
    scale[axis] = std::isfinite(s) ? s : 0;
  }
  const Float4 origin = lanes(centroids.lo), scale4 = lanes(scale);
  const Int4 lastBin{bins - 1, bins - 1, bins - 1, bins - 1};
  auto binOne = [&](const Item& it, int set) {
    const Float4 itemLo = lanes(it.bounds.lo), itemHi = lanes(it.bounds.hi);
    const Int4 raw = __builtin_convertvector((lanes(it.centroid) - origin) * scale4, Int4);
    const Int4 bin = raw < lastBin ? raw : lastBin;
    for (int axis = 0; axis < 3; ++axis) {
      const int b = bin[axis];
      binLo[set][axis][b] = vmin(binLo[set][axis][b], itemLo);
      binHi[set][axis][b] = vmax(binHi[set][axis][b], itemHi);
      ++binCount[set][axis][b];
    }
  };
  size_t i = begin;
  for (; i + 1 < end; i += 2) binOne(items[i], 0), binOne(items[i + 1], 1);
  if (i < end) binOne(items[i], 0);
  for (int axis = 0; axis < 3; ++axis) {
    if (!(scale[axis] > 0)) continue;
    Float4 mergedLo[kBins], mergedHi[kBins];
    uint32_t mergedCount[kBins];
    for (int b = 0; b < bins; ++b) {
      mergedLo[b] = vmin(binLo[0][axis][b], binLo[1][axis][b]);
      mergedHi[b] = vmax(binHi[0][axis][b], binHi[1][axis][b]);
      mergedCount[b] = binCount[0][axis][b] + binCount[1][axis][b];
    }
    std::array<float, kBins - 1> leftCost;
    Float4 accLo = splat4(kInfinity), accHi = splat4(-kInfinity);
    size_t count = 0;
    for (int b = 0; b < bins - 1; ++b) {
      accLo = vmin(accLo, mergedLo[b]), accHi = vmax(accHi, mergedHi[b]);
      count += mergedCount[b];
      leftCost[b] = area(accLo, accHi) * tests(count);
    }
    accLo = splat4(kInfinity), accHi = splat4(-kInfinity);
    count = 0;
    for (int b = bins - 1; b > 0; --b) {
      accLo = vmin(accLo, mergedLo[b]), accHi = vmax(accHi, mergedHi[b]);
      count += mergedCount[b];
      const float cost = leftCost[b - 1] + area(accLo, accHi) * tests(count);
      if (cost < bestCost) bestCost = cost, bestAxis = axis, bestSplit = b;
    }
  }

  size_t mid;
  bool sahLeaf = false;
  if (bestAxis < 0 || depth >= kMaxSahDepth) {  // no SAH split (all centroids equal), or too deep
    if (n <= options_.maxLeaf) return makeLeaf();
    bestAxis = bestAxis < 0 ? 0 : bestAxis;
    mid = begin + n / 2;
    std::nth_element(
        items.begin() + begin, items.begin() + mid, items.begin() + end,
        [&](const Item& a, const Item& b) { return a.centroid[bestAxis] < b.centroid[bestAxis]; });
  } else {
    const float splitCost = kTraversalCost + bestCost / std::max(area(bounds), 1e-30f);
    sahLeaf = n <= options_.maxLeaf && tests(n) <= splitCost;
    if (sahLeaf && (mixed || !options_.splitSahLeaves)) return makeLeaf();
    if (sahLeaf) {
      // Split into a full packet and the rest along the best axis, for a wide tree that opens
      // this node (with maxLeaf ≤ 2 packets, that is two leaves and no further work).
      mid = begin + options_.packet;
      std::nth_element(items.begin() + begin, items.begin() + mid, items.begin() + end,
                       [&](const Item& a, const Item& b) {
                         return a.centroid[bestAxis] < b.centroid[bestAxis];
                       });
    } else {
      auto it = std::partition(items.begin() + begin, items.begin() + end, [&](const Item& item) {
        return std::min(bins - 1, int((item.centroid[bestAxis] - centroids.lo[bestAxis]) *
                                      scale[bestAxis])) < bestSplit;
      });
      mid = size_t(it - items.begin());
    }
  }
  return children(mid, bestAxis, sahLeaf);
}

}  // namespace kousen
