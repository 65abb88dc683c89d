// Building the eight-wide tree: the binary SAH tree over every item's box, collapsed into
// eight-wide nodes, then the leaves' packets filled.

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "kousen/accel/bvh8.h"
#include "kousen/util/parallel.h"

namespace kousen {

namespace {

using V4 = Bvh8::V4;
constexpr uint32_t kNodeScale = Bvh8::kNodeScale;
static_assert(sizeof(Bvh8::Node) % 8 == 0);
constexpr size_t kMaxNodes = size_t(std::numeric_limits<int32_t>::max()) / kNodeScale;
// A leaf's first packet is stored in 25 bits of its reference.
constexpr size_t kMaxPackets = size_t(1) << 25;

double area(const Bounds3& b) {
  const Vec3 e = b.hi - b.lo;
  return double(e.x) * e.y + double(e.y) * e.z + double(e.z) * e.x;
}

// Where item i of the build comes from: items are numbered triangles first (mesh by mesh), then
// spheres, then shapes.
struct Numbering {
  std::vector<size_t> meshStart;  // the first item of each mesh, and the number of triangles
  size_t spheresStart, shapesStart, total;

  explicit Numbering(const Bvh8::Contents& c) {
    size_t n = 0;
    for (const auto& m : c.meshes) meshStart.push_back(n), n += m.triangles.size();
    meshStart.push_back(n);
    spheresStart = n;
    shapesStart = n + c.spheres.size();
    total = shapesStart + c.shapes.size();
  }
  Bvh8::Kind kind(size_t i) const {
    return i < spheresStart  ? Bvh8::Kind::kTriangle
           : i < shapesStart ? Bvh8::Kind::kSphere
                             : Bvh8::Kind::kShape;
  }
  // For a triangle item: its mesh.
  size_t mesh(size_t i) const {
    return size_t(std::upper_bound(meshStart.begin(), meshStart.end(), i) - meshStart.begin()) - 1;
  }
};

}  // namespace

Bvh8::Bvh8(const Contents& contents) {
  const Numbering number(contents);
  if (number.total == 0) return;
  if (number.spheresStart >= (size_t(1) << 27))
    throw std::length_error("2^27 triangles or more are too many for one BVH");
  BvhTree::Array<Bounds3> boxes(number.total);
  for (size_t m = 0; m < contents.meshes.size(); ++m) {
    const TriangleMesh& mesh = *contents.meshes[m].mesh;
    const std::vector<uint32_t>& triangles = contents.meshes[m].triangles;
    Bounds3* out = &boxes[number.meshStart[m]];
    parallelFor(triangles.size(), 16384, 0, [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i)
        for (int k = 0; k < 3; ++k)
          out[i].extend(mesh.positions[mesh.indices[3 * size_t(triangles[i]) + k]]);
    });
  }
  for (size_t s = 0; s < contents.spheres.size(); ++s) {
    const Contents::Sphere& sphere = contents.spheres[s];
    boxes[number.spheresStart + s] = {sphere.center - Vec3{sphere.radius},
                                      sphere.center + Vec3{sphere.radius}};  // Sphere::bounds()
  }
  for (size_t s = 0; s < contents.shapes.size(); ++s)
    boxes[number.shapesStart + s] = contents.shapes[s]->bounds();
  // Kinds go to the binary build only where there is more than one (it then keeps them apart in
  // its leaves); the collapse reads every leaf's from them. A tree of triangles needs none.
  std::vector<uint8_t> kinds;
  if (number.spheresStart < number.total) {
    kinds.resize(number.total);
    for (size_t i = 0; i < number.total; ++i) kinds[i] = uint8_t(number.kind(i));
  }
  const bool mixed =
      std::any_of(kinds.begin(), kinds.end(), [&](uint8_t k) { return k != kinds[0]; });
  const BvhTree tree(
      boxes, {.maxLeaf = 8,
              .packet = 4,
              .splitSahLeaves = true,
              .kinds = mixed ? std::span<const uint8_t>(kinds) : std::span<const uint8_t>()});
  bounds_ = tree.nodes()[0].bounds;
  // At most one eight-wide node per binary inner node, reserved once (growing would copy; the
  // pages of the unused rest are never touched).
  nodes_.reserve(tree.stats().leaves);
  nodes_.push_back({});
  std::vector<Leaf> leaves;
  leaves.reserve(tree.stats().leaves);
  size_t packets[3] = {};
  collapse(tree, kinds, 0, 0, leaves, packets);
  // The nodes are laid out; filling the packets (gathering every vertex) is the bulk of the work
  // and each leaf's packets are its own, so the leaves are filled side by side.
  packets_.resize(packets[0]);
  spheres_.resize(packets[1]);
  shapes_.resize(packets[2]);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  parallelFor(leaves.size(), 1024, 0, [&](size_t beginLeaf, size_t endLeaf) {
    for (size_t l = beginLeaf; l < endLeaf; ++l) {
      const Leaf& leaf = leaves[l];
      const uint32_t end = leaf.begin + leaf.count;
      if (leaf.kind == Kind::kShape) {
        for (uint32_t slot = leaf.begin; slot < end; ++slot) {
          const uint32_t s = uint32_t(tree.order()[slot] - number.shapesStart);
          shapes_[leaf.first + (slot - leaf.begin)] = {contents.shapes[s], s};
        }
        continue;
      }
      for (uint32_t begin = leaf.begin, k = leaf.first; begin < end; begin += 4, ++k) {
        if (leaf.kind == Kind::kTriangle) {
          Packet& p = packets_[k];
          for (auto& vertex : p.p)
            for (V4& axis : vertex) axis = splat4(kNaN);
          for (uint32_t& index : p.index) index = 0;
          for (uint32_t lane = 0; lane < 4 && begin + lane < end; ++lane) {
            const size_t i = tree.order()[begin + lane], m = number.mesh(i);
            const Contents::Mesh& cm = contents.meshes[m];
            const uint32_t t = cm.triangles[i - number.meshStart[m]];
            for (int v = 0; v < 3; ++v) {
              const Vec3& q = cm.mesh->positions[cm.mesh->indices[3 * size_t(t) + v]];
              for (int a = 0; a < 3; ++a) p.p[v][a][lane] = q[a];
            }
            p.index[lane] = cm.firstId + t;
          }
        } else {
          SpherePacket& p = spheres_[k];
          for (V4& axis : p.center) axis = splat4(kNaN);
          p.radius = p.centerMax = splat4(kNaN);
          for (uint32_t& index : p.index) index = 0;
          for (uint32_t lane = 0; lane < 4 && begin + lane < end; ++lane) {
            const uint32_t s = uint32_t(tree.order()[begin + lane] - number.spheresStart);
            const Contents::Sphere& sphere = contents.spheres[s];
            for (int a = 0; a < 3; ++a) p.center[a][lane] = sphere.center[a];
            p.radius[lane] = sphere.radius;
            p.centerMax[lane] = maxComponent(abs(sphere.center));
            p.index[lane] = s;
          }
        }
      }
    }
  });
}

void Bvh8::collapse(const BvhTree& tree, std::span<const uint8_t> kinds, uint32_t binaryNode,
                    uint32_t into, std::vector<Leaf>& leaves, size_t (&packets)[3]) {
  const auto& bin = tree.nodes();
  // Up to eight children: open the largest inner child until there are eight (or only leaves).
  // That opens nodes the SAH would have kept as leaves, too, as Embree's wide builders do: a
  // free slot costs as much to test as a used one, and a smaller box is entered less often.
  uint32_t kids[8];
  int count = 0;
  if (bin[binaryNode].count) {
    kids[count++] = binaryNode;  // a tree that is a single leaf
  } else {
    kids[count++] = binaryNode + 1;
    kids[count++] = bin[binaryNode].offset;
    while (count < 8) {
      int best = -1;
      float bestArea = -1;
      for (int i = 0; i < count; ++i) {
        const BvhTree::Node& k = bin[kids[i]];
        if (k.count) continue;
        const Vec3 e = k.bounds.hi - k.bounds.lo;
        const float area = e.x * e.y + e.y * e.z + e.z * e.x;
        if (area > bestArea) bestArea = area, best = i;
      }
      if (best < 0) break;
      const uint32_t open = kids[best];
      kids[best] = open + 1;
      kids[count++] = bin[open].offset;
    }
  }
  const auto probability = [root = area(bounds_)](const Bounds3& b) {
    return root > 0 ? area(b) / root : 1.0;
  };
  sahCost_ += probability(bin[binaryNode].bounds);
  Node node;
  for (int a = 0; a < 3; ++a)
    node.bounds[a] = Bvh8::V8{} + kInfinity, node.bounds[a + 3] = Bvh8::V8{} - kInfinity;
  for (int32_t& c : node.child) c = 0;
  for (int i = 0; i < count; ++i) {
    const BvhTree::Node& k = bin[kids[i]];
    for (int a = 0; a < 3; ++a)
      node.bounds[a][i] = k.bounds.lo[a], node.bounds[a + 3][i] = k.bounds.hi[a];
    if (!k.count && !k.sahLeaf) {
      if (nodes_.size() >= kMaxNodes)
        throw std::length_error(
            "a scene this large needs more BVH nodes than one tree can refer to");
      node.child[i] = int32_t(nodes_.size() * kNodeScale);
      nodes_.push_back({});
      continue;
    }
    // A leaf, or a subtree the SAH made one (of one kind, as every leaf): its items are the
    // slots from its leftmost leaf's to its rightmost leaf's.
    uint32_t first = kids[i], last = kids[i];
    while (!bin[first].count) ++first;
    while (!bin[last].count) last = bin[last].offset;
    const uint32_t begin = bin[first].offset, end = bin[last].offset + bin[last].count;
    const Kind kind = kinds.empty() ? Kind::kTriangle : Kind(kinds[tree.order()[begin]]);
    const uint32_t n = kind == Kind::kShape ? end - begin : (end - begin + 3) / 4;
    const size_t at = packets[int(kind)];
    if (at + n > kMaxPackets) throw std::length_error("too many items for one BVH's leaves");
    node.child[i] = ~int32_t(uint32_t(at) * 64 + uint32_t(kind) * 16 + n);
    sahCost_ += n * probability(k.bounds);
    leaves.push_back({begin, end - begin, kind, uint32_t(at)});
    packets[int(kind)] += n;
  }
  nodes_[into] = node;
  for (int i = 0; i < count; ++i)
    if (!bin[kids[i]].count && !bin[kids[i]].sahLeaf)
      collapse(tree, kinds, kids[i], uint32_t(node.child[i]) / kNodeScale, leaves, packets);
}

}  // namespace kousen
