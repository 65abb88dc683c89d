#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>

#include "kousen/accel/bvh.h"
#include "kousen/accel/linear.h"
#include "kousen/accel/mesh_shape.h"
#include "kousen/geometry/instance.h"
#include "kousen/geometry/metaballs.h"
#include "kousen/geometry/plane.h"
#include "kousen/geometry/sphere.h"
#include "kousen/geometry/sphere_mesh.h"
#include "kousen/geometry/triangle.h"
#include "kousen/material/material.h"
#include "kousen/scene/obj_reader.h"
#include "kousen/util/parallel.h"

namespace kousen {

// The arrays of an eight-wide tree, for checking its invariants.
struct Bvh8Access {
  static const auto& nodes(const Bvh8& b) { return b.nodes_; }
  static const auto& packets(const Bvh8& b) { return b.packets_; }
  static const auto& spheres(const Bvh8& b) { return b.spheres_; }
  static const auto& shapes(const Bvh8& b) { return b.shapes_; }
};

namespace {

bool inside(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
}

// The eight-wide tree walked from its root: every node reached once, every slot's box inside
// its parent's, an unused slot an empty box (never entered), no reference back to the root,
// and every packet of every kind (every entry of a shape leaf) in exactly one leaf, for which
// `leaf(kind, packet, lo, hi)` is called with the leaf's box.
void walkTree(const Bvh8& bvh,
              const std::function<void(Bvh8::Kind, uint32_t, const Vec3&, const Vec3&)>& leaf) {
  const auto& nodes = Bvh8Access::nodes(bvh);
  ASSERT_FALSE(nodes.empty());
  std::vector<int> nodeSeen(nodes.size());
  std::vector<int> packetSeen[3] = {std::vector<int>(Bvh8Access::packets(bvh).size()),
                                    std::vector<int>(Bvh8Access::spheres(bvh).size()),
                                    std::vector<int>(Bvh8Access::shapes(bvh).size())};
  struct Pending {
    int32_t ref;
    Vec3 lo, hi;
  };
  std::vector<Pending> pending = {{0, bvh.bounds().lo, bvh.bounds().hi}};
  while (!pending.empty()) {
    const Pending at = pending.back();
    pending.pop_back();
    ASSERT_EQ(size_t(at.ref) * 8 % sizeof(Bvh8::Node), 0u);
    const size_t index = size_t(at.ref) * 8 / sizeof(Bvh8::Node);
    ASSERT_LT(index, nodes.size());
    ++nodeSeen[index];
    const Bvh8::Node& n = nodes[index];
    for (int s = 0; s < 8; ++s) {
      const Vec3 lo{n.bounds[0][s], n.bounds[1][s], n.bounds[2][s]},
          hi{n.bounds[3][s], n.bounds[4][s], n.bounds[5][s]};
      if (!(lo.x <= hi.x)) {
        EXPECT_TRUE(lo.x > hi.x && lo.y > hi.y && lo.z > hi.z) << "node " << index;
        EXPECT_EQ(n.child[s], 0) << "node " << index << " slot " << s;
        continue;
      }
      EXPECT_TRUE(inside(lo, at.lo, at.hi) && inside(hi, at.lo, at.hi)) << "node " << index;
      if (n.child[s] >= 0) {
        EXPECT_NE(n.child[s], 0) << "the root as a child";
        pending.push_back({n.child[s], lo, hi});
        continue;
      }
      const uint32_t code = ~uint32_t(n.child[s]), first = code >> 6, count = code & 15;
      const uint32_t kind = (code >> 4) & 3;
      ASSERT_LT(kind, 3u);
      EXPECT_GE(count, 1u);
      ASSERT_LE(first + count, packetSeen[kind].size());
      for (uint32_t k = first; k < first + count; ++k) {
        ++packetSeen[kind][k];
        leaf(Bvh8::Kind(kind), k, lo, hi);
      }
    }
  }
  for (size_t i = 0; i < nodes.size(); ++i) EXPECT_EQ(nodeSeen[i], 1) << "node " << i;
  for (const auto& seen : packetSeen)
    for (size_t k = 0; k < seen.size(); ++k) EXPECT_EQ(seen[k], 1) << "packet " << k;
}

// Random spheres and triangles (and a plane) in a box, owned here: the triangles each a shape
// of its own (Triangle, tested through its intersect from the tree's leaves), or all one mesh
// placed directly (whose triangles the tree takes in), or with both, the first half the one
// way and the second half the other.
struct Soup {
  std::vector<std::unique_ptr<Shape>> shapes;
  std::vector<Primitive> prims;
  Material material;

  enum Triangles { kShapes = 1, kMesh = 2 };
  explicit Soup(int spheres, int triangles, bool plane, uint32_t seed, int as = kShapes) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-10, 10), s(0.05f, 1.0f);
    for (int i = 0; i < spheres; ++i)
      add(std::make_unique<Sphere>(Vec3{u(rng), u(rng), u(rng)}, s(rng)));
    auto mesh = std::make_shared<TriangleMesh>();
    for (int i = 0; i < triangles; ++i) {
      const Vec3 c{u(rng), u(rng), u(rng)};
      for (int k = 0; k < 3; ++k)
        mesh->positions.push_back(c + Vec3{s(rng), s(rng), s(rng)} * 2 - Vec3{1});
      for (int k = 0; k < 3; ++k) mesh->indices.push_back(uint32_t(3 * i + k));
    }
    const int split = as == kMesh ? 0 : as == kShapes ? triangles : triangles / 2;
    for (int i = 0; i < split; ++i) add(std::make_unique<Triangle>(mesh, uint32_t(i)));
    if (split < triangles) {
      auto rest = std::make_shared<TriangleMesh>();
      rest->positions.assign(mesh->positions.begin() + 3 * split, mesh->positions.end());
      for (uint32_t k = 0; k < rest->positions.size(); ++k) rest->indices.push_back(k);
      add(std::make_unique<MeshShape>(rest));
    }
    if (plane) add(std::make_unique<Plane>(Vec3{0, -12, 0}, Vec3{0.1f, 1, 0}));
  }
  void add(std::unique_ptr<Shape> shape) {
    prims.push_back({shape.get(), &material});
    shapes.push_back(std::move(shape));
  }
};

// The scene tree holds every bounded primitive once where the aggregate says: a directly placed
// mesh's triangles with area each in one lane of a triangle packet (with the mesh's vertices),
// each sphere that stays put in one lane of a sphere packet (with its centre and radius), every
// other bounded shape in one shape entry; each inside its leaf's box. Planes are not in it.
void expectInvariants(const BvhAggregate& bvh, const std::vector<Primitive>& prims) {
  const Bvh8& tree = bvh.tree();
  std::vector<const MeshShape*> meshes;
  std::vector<const Sphere*> spheres;
  std::vector<const Shape*> others;
  size_t planes = 0;
  for (const Primitive& p : prims) {
    if (const auto* m = dynamic_cast<const MeshShape*>(p.shape))
      meshes.push_back(m);
    else if (const auto* s = dynamic_cast<const Sphere*>(p.shape); s && !s->moves())
      spheres.push_back(s);
    else if (p.shape->bounds().isBounded())
      others.push_back(p.shape);
    else
      ++planes;
  }
  const BvhAggregate::Census census = bvh.census();
  EXPECT_EQ(census.meshes, meshes.size());
  EXPECT_EQ(census.spheres, spheres.size());
  EXPECT_EQ(census.shapes, others.size());
  EXPECT_EQ(census.planes + census.unbounded, planes);
  if (meshes.empty() && spheres.empty() && others.empty()) return;
  // Triangle ids run mesh after mesh in the given order, each from the last's end.
  std::vector<uint32_t> firstId;
  uint32_t id = 0;
  for (const MeshShape* m : meshes)
    firstId.push_back(id), id += uint32_t(m->mesh().triangleCount());
  std::vector<int> triangleSeen(id), sphereSeen(spheres.size()), shapeSeen(others.size());
  walkTree(tree, [&](Bvh8::Kind kind, uint32_t k, const Vec3& lo, const Vec3& hi) {
    if (kind == Bvh8::Kind::kShape) {
      const auto& e = Bvh8Access::shapes(tree)[k];
      ASSERT_LT(e.index, others.size());
      EXPECT_EQ(e.shape, others[e.index]);
      ++shapeSeen[e.index];
      EXPECT_TRUE(inside(e.shape->bounds().lo, lo, hi) && inside(e.shape->bounds().hi, lo, hi));
      return;
    }
    for (int lane = 0; lane < 4; ++lane) {
      if (kind == Bvh8::Kind::kSphere) {
        const auto& p = Bvh8Access::spheres(tree)[k];
        if (std::isnan(p.center[0][lane])) continue;  // an unused lane
        ASSERT_LT(p.index[lane], spheres.size());
        const Sphere& s = *spheres[p.index[lane]];
        ++sphereSeen[p.index[lane]];
        EXPECT_EQ(Vec3(p.center[0][lane], p.center[1][lane], p.center[2][lane]), s.center());
        EXPECT_EQ(p.radius[lane], s.radius());
        EXPECT_TRUE(inside(s.bounds().lo, lo, hi) && inside(s.bounds().hi, lo, hi));
        continue;
      }
      const auto& p = Bvh8Access::packets(tree)[k];
      if (std::isnan(p.p[0][0][lane])) continue;
      const uint32_t t = p.index[lane];
      ASSERT_LT(t, triangleSeen.size());
      ++triangleSeen[t];
      const size_t m =
          size_t(std::upper_bound(firstId.begin(), firstId.end(), t) - firstId.begin()) - 1;
      const TriangleMesh& mesh = meshes[m]->mesh();
      for (int v = 0; v < 3; ++v) {
        const Vec3 q{p.p[v][0][lane], p.p[v][1][lane], p.p[v][2][lane]};
        EXPECT_EQ(q, mesh.positions[mesh.indices[3 * size_t(t - firstId[m]) + v]]);
        EXPECT_TRUE(inside(q, lo, hi)) << "triangle " << t;
      }
    }
  });
  for (size_t m = 0; m < meshes.size(); ++m)
    for (uint32_t t = 0; t < meshes[m]->mesh().triangleCount(); ++t)
      EXPECT_EQ(triangleSeen[firstId[m] + t], meshes[m]->mesh().isDegenerate(t) ? 0 : 1)
          << "mesh " << m << " triangle " << t;
  for (size_t i = 0; i < spheres.size(); ++i) EXPECT_EQ(sphereSeen[i], 1) << "sphere " << i;
  for (size_t i = 0; i < others.size(); ++i) EXPECT_EQ(shapeSeen[i], 1) << "shape " << i;
}

// BVH and brute force must agree ray by ray: the same nearest t, the same occlusion answer.
void expectAgreement(const std::vector<Primitive>& prims, uint32_t seed, int rays) {
  const BvhAggregate bvh(prims);
  const LinearAggregate linear(prims);
  Bounds3 box;
  for (const Primitive& p : prims)
    if (p.shape->bounds().isBounded())
      box = {min(box.lo, p.shape->bounds().lo), max(box.hi, p.shape->bounds().hi)};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-15, 15), unit(0, 1);
  std::normal_distribution<float> g;
  int hits = 0;
  for (int i = 0; i < rays; ++i) {
    // Half the rays in random directions, half aimed at a random point of the primitives' box.
    const Vec3 o{u(rng), u(rng), u(rng)};
    const Vec3 target = box.lo + (box.hi - box.lo) * Vec3{unit(rng), unit(rng), unit(rng)};
    Ray ray{o, i % 2 ? Vec3{g(rng), g(rng), g(rng)} : target - o};
    if (i % 4 == 0) ray.tMax = std::abs(u(rng));  // segments, as shadow rays are
    if (i % 3 == 0) ray.time = unit(rng);         // where moving spheres have gone
    const auto a = bvh.intersect(ray), b = linear.intersect(ray);
    ASSERT_EQ(bool(a), bool(b)) << "ray " << i;
    if (a) {
      ++hits;
      EXPECT_EQ(a->shapeHit.t, b->shapeHit.t) << "ray " << i;
    }
    EXPECT_EQ(bvh.occluded(ray), linear.occluded(ray)) << "ray " << i;
  }
  EXPECT_GT(hits, rays / 20);
}

// The BVH arrays' allocator: SIMD nodes keep their 32-byte alignment in small arrays and large
// ones (2 MiB blocks), and growing keeps the contents.
TEST(HugePageAllocator, KeepsAlignmentAndContents) {
  struct alignas(32) Wide {
    float lanes[8];
  };
  for (size_t n : {size_t(1), size_t(3), size_t(100), size_t(70000), size_t(200000)}) {
    BvhTree::Array<Wide> a(n);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(a.data()) % 32, 0u) << n;
    a.back().lanes[7] = float(n);
    a.push_back({});  // reallocates: the last old element moves with its value
    EXPECT_EQ(a[n - 1].lanes[7], float(n));
    EXPECT_EQ(reinterpret_cast<uintptr_t>(a.data()) % 32, 0u) << n;
  }
}

// A soup of every kind the scene's tree holds: spheres (two of them moving), triangles both as
// shapes of their own and as one mesh, instances of a mesh, a metaball group, and a plane
// beside the tree.
Soup everyKind(int spheres, int triangles, uint32_t seed) {
  Soup soup(spheres, triangles, true, seed, Soup::kShapes | Soup::kMesh);
  soup.add(std::make_unique<Sphere>(Vec3{1, 2, 3}, 0.5f, Vec3{2, 2, 3}));
  soup.add(std::make_unique<Sphere>(Vec3{-4, 0, 1}, 1.0f, Vec3{-4, 1, 1}));
  soup.shapes.push_back(std::make_unique<MeshShape>(makeSphereMesh({0, 0, 0}, 1, 300)));
  const Shape& ball = *soup.shapes.back();
  soup.add(std::make_unique<Instance>(
      ball, Transform::scale({1, 2, 1}).then(Transform::translate({3, -3, 2}))));
  soup.add(std::make_unique<Instance>(ball, Transform::translate({-6, 5, -2})));
  soup.add(std::make_unique<Metaballs>(
      std::vector<Metaballs::Ball>{{{-2, 4, -1}, 1.2f, 1}, {{-1.2f, 4, -1}, 1, 1}}, 0.5f,
      Metaballs::Kernel::kQuartic));
  return soup;
}

TEST(Bvh, InvariantsHoldOnASoupOfEveryKind) {
  const Soup soup = everyKind(300, 3000, 1);
  const BvhAggregate bvh(soup.prims);
  const BvhAggregate::Census c = bvh.census();
  EXPECT_EQ(c.meshes, 1u);
  EXPECT_EQ(c.spheres, 300u);
  EXPECT_EQ(c.shapes, 1500u + 2 + 2 + 1);  // the triangle shapes, moving spheres, instances, blob
  EXPECT_EQ(c.planes, 1u);
  expectInvariants(bvh, soup.prims);
  EXPECT_GT(bvh.tree().sahCost(), 0);
}

// `count` boxes in [-100, 100]³, of sides up to `size`.
std::vector<Bounds3> randomBoxes(size_t count, float size, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-100, 100), s(0, size);
  std::vector<Bounds3> boxes(count);
  for (Bounds3& b : boxes) {
    b.extend({u(rng), u(rng), u(rng)});
    b.extend(b.lo + Vec3{s(rng), s(rng), s(rng)});
  }
  return boxes;
}

// Where the SAH would make a leaf of mixed kinds, the binary build splits it by kind instead:
// every leaf then holds one kind, and the tree still holds every box once.
TEST(BvhTree, LeavesHoldOneKind) {
  const std::vector<Bounds3> boxes = randomBoxes(20000, 3, 6);
  std::vector<uint8_t> kinds(boxes.size());
  for (size_t i = 0; i < kinds.size(); ++i) kinds[i] = uint8_t(i * 7 % 3);
  for (const bool split : {false, true}) {
    const BvhTree tree(boxes, {.maxLeaf = 8, .packet = 4, .splitSahLeaves = split, .kinds = kinds});
    std::vector<int> seen(boxes.size());
    size_t leaves = 0;
    for (const BvhTree::Node& n : tree.nodes()) {
      if (!n.count) continue;
      ++leaves;
      for (uint32_t k = n.offset; k < n.offset + n.count; ++k) {
        ++seen[tree.order()[k]];
        EXPECT_EQ(kinds[tree.order()[k]], kinds[tree.order()[n.offset]]) << "leaf at " << n.offset;
      }
    }
    for (size_t k = 0; k < boxes.size(); ++k) ASSERT_EQ(seen[k], 1) << "box " << k;
    EXPECT_GT(leaves, boxes.size() / 8);
  }
}

// Large subtrees are built concurrently and spliced: the tree must be the one a single thread
// builds, node for node, and keep the invariants.
TEST(BvhTree, ParallelBuildEqualsTheSequentialOne) {
  const std::vector<Bounds3> boxes = randomBoxes(100000, 2, 9);
  BvhTree one, two;
  withWorkers(1, [&] { one = BvhTree(boxes, {.maxLeaf = 4, .packet = 4}); });
  withWorkers(2, [&] { two = BvhTree(boxes, {.maxLeaf = 4, .packet = 4}); });
  ASSERT_EQ(one.nodes().size(), two.nodes().size());
  for (size_t i = 0; i < one.nodes().size(); ++i) {
    const auto &a = one.nodes()[i], &b = two.nodes()[i];
    ASSERT_TRUE(a.offset == b.offset && a.count == b.count && a.axis == b.axis &&
                a.bounds.lo == b.bounds.lo && a.bounds.hi == b.bounds.hi)
        << "node " << i;
  }
  EXPECT_EQ(one.order(), two.order());
  EXPECT_EQ(one.stats().leaves, two.stats().leaves);
  EXPECT_EQ(one.stats().depth, two.stats().depth);
  // Every item in exactly one leaf, every child inside its parent.
  std::vector<int> seen(boxes.size());
  const auto& nodes = two.nodes();
  for (size_t i = 0; i < nodes.size(); ++i) {
    const auto& n = nodes[i];
    if (n.count) {
      for (uint32_t k = n.offset; k < n.offset + n.count; ++k) ++seen[two.order()[k]];
      continue;
    }
    for (uint32_t child : {uint32_t(i + 1), n.offset}) {
      ASSERT_LT(child, nodes.size());
      EXPECT_TRUE(n.bounds.contains(nodes[child].bounds.lo) &&
                  n.bounds.contains(nodes[child].bounds.hi))
          << "node " << i;
    }
  }
  for (size_t k = 0; k < boxes.size(); ++k) ASSERT_EQ(seen[k], 1) << "box " << k;
}

// With splitSahLeaves the SAH's leaves of more than a packet are split on, and marked: cutting
// the tree at the marks must give back exactly the leaves of the tree built without the option.
TEST(BvhTree, SplitSahLeavesMarksTheLeavesTheSahChose) {
  const std::vector<Bounds3> boxes = randomBoxes(20000, 3, 4);
  const BvhTree plain(boxes, {.maxLeaf = 8, .packet = 4});
  const BvhTree split(boxes, {.maxLeaf = 8, .packet = 4, .splitSahLeaves = true});
  // The leaves as sets of box indices, each sorted; `cut` stops at marked nodes.
  auto leafSets = [](const BvhTree& tree, bool cut) {
    std::vector<std::vector<uint32_t>> sets;
    std::vector<uint32_t> stack{0};
    while (!stack.empty()) {
      const uint32_t i = stack.back();
      stack.pop_back();
      const BvhTree::Node& n = tree.nodes()[i];
      if (!n.count && !(cut && n.sahLeaf)) {
        stack.push_back(i + 1), stack.push_back(n.offset);
        continue;
      }
      std::vector<uint32_t> items, below{i};
      while (!below.empty()) {  // every leaf under the node
        const BvhTree::Node& m = tree.nodes()[below.back()];
        const uint32_t j = below.back();
        below.pop_back();
        if (!m.count) {
          below.push_back(j + 1), below.push_back(m.offset);
          continue;
        }
        for (uint32_t k = m.offset; k < m.offset + m.count; ++k) items.push_back(tree.order()[k]);
      }
      std::sort(items.begin(), items.end());
      sets.push_back(items);
    }
    std::sort(sets.begin(), sets.end());
    return sets;
  };
  size_t marked = 0;
  for (const BvhTree::Node& n : split.nodes()) {
    EXPECT_LE(n.count, 4u);
    marked += n.sahLeaf;
  }
  EXPECT_GT(marked, 100u);  // the SAH keeps many leaves of 5 to 8 boxes here
  for (const BvhTree::Node& n : plain.nodes()) EXPECT_FALSE(n.sahLeaf);
  EXPECT_EQ(leafSets(split, true), leafSets(plain, false));
}

// The SAH cost of the mesh tree in Embree's measure: one triangle is the root node's test and
// one packet's, both certain.
// The collapsed eight-wide tree, walked from its root: every node reached once, every slot's
// box inside its parent's, an unused slot an empty box (never entered), every triangle given
// to the build in exactly one lane of one packet with the mesh's own vertices, inside its
// leaf's box, and the triangles left out nowhere.
TEST(Bvh8, InvariantsHoldAfterTheCollapse) {
  const auto mesh = makeSphereMesh({3, -2, 1}, 2, 20000, /*bumpy=*/true);
  std::vector<uint32_t> triangles;
  for (uint32_t t = 0; t < mesh->triangleCount(); ++t)
    if (t % 97 != 5) triangles.push_back(t);
  const Bvh8 bvh(*mesh, triangles);
  EXPECT_TRUE(bvh.onlyTriangles());
  std::vector<int> triangleSeen(mesh->triangleCount());
  walkTree(bvh, [&](Bvh8::Kind kind, uint32_t k, const Vec3& lo, const Vec3& hi) {
    ASSERT_EQ(kind, Bvh8::Kind::kTriangle);
    const auto& packet = Bvh8Access::packets(bvh)[k];
    for (int lane = 0; lane < 4; ++lane) {
      if (std::isnan(packet.p[0][0][lane])) continue;  // an unused lane
      const uint32_t t = packet.index[lane];
      ASSERT_LT(t, mesh->triangleCount());
      ++triangleSeen[t];
      for (int v = 0; v < 3; ++v) {
        const Vec3 q{packet.p[v][0][lane], packet.p[v][1][lane], packet.p[v][2][lane]};
        EXPECT_EQ(q, mesh->positions[mesh->indices[3 * t + v]]) << "triangle " << t;
        EXPECT_TRUE(inside(q, lo, hi)) << "triangle " << t;
      }
    }
  });
  for (uint32_t t = 0; t < mesh->triangleCount(); ++t)
    EXPECT_EQ(triangleSeen[t], t % 97 != 5 ? 1 : 0) << "triangle " << t;
}

TEST(MeshShape, SahCostCountsNodeAndPacketTests) {
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh->indices = {0, 1, 2};
  EXPECT_DOUBLE_EQ(MeshShape(mesh).sahCost(), 2.0);
  // Two clusters of four (one packet each) far apart: the root, then each packet with the
  // probability of entering its box, its half area (1 × 1) over the root's (101 × 1).
  mesh->indices.clear();
  for (const float x : {0.0f, 100.0f})
    for (int k = 0; k < 4; ++k) {
      const auto base = uint32_t(mesh->positions.size());
      mesh->positions.insert(mesh->positions.end(), {{x, 0, 0}, {x + 1, 0, 0}, {x, 1, 0}});
      mesh->indices.insert(mesh->indices.end(), {base, base + 1, base + 2});
    }
  EXPECT_NEAR(MeshShape(mesh).sahCost(), 1 + 2 * 1.0 / 101, 1e-6);
}

TEST(Bvh, AgreesWithBruteForceOnSpheresTrianglesAndPlanes) {
  const Soup soup(200, 2000, true, 2);
  expectAgreement(soup.prims, 3, 20000);
}

// The triangles of a mesh placed directly are taken into the scene's tree: the same hits as the
// mesh tested through its own tree, among spheres in packets and a plane.
TEST(Bvh, AgreesWithBruteForceWithAMeshInTheSceneTree) {
  const Soup soup(200, 2000, true, 4, Soup::kMesh);
  expectAgreement(soup.prims, 5, 20000);
  const Soup meshOnly(0, 3000, false, 6, Soup::kMesh);
  expectAgreement(meshOnly.prims, 7, 20000);
  const Soup spheresOnly(500, 0, false, 8);
  expectAgreement(spheresOnly.prims, 9, 20000);
}

// Every kind at once: packed spheres, moving spheres (rays at random times), triangles as
// shapes and as a mesh in the tree, instances and a metaball group through their own tests.
TEST(Bvh, AgreesWithBruteForceOnEveryKind) {
  const Soup soup = everyKind(200, 1500, 10);
  expectAgreement(soup.prims, 11, 20000);
}

// The sphere packets are Sphere::intersect lane by lane: the very same t, also for rays from
// inside, from the surface a ray leaves, and for spheres far from the origin.
TEST(Bvh, SpherePacketsGiveSphereIntersectsHits) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<float> u(-1, 1), r(0.01f, 3);
  std::normal_distribution<float> g;
  for (const float offset : {0.0f, 1e4f}) {
    Soup soup(0, 0, false, 0);
    std::vector<const Sphere*> spheres;
    for (int i = 0; i < 64; ++i) {
      auto s = std::make_unique<Sphere>(Vec3{offset} + Vec3{u(rng), u(rng), u(rng)} * 10, r(rng));
      spheres.push_back(s.get());
      soup.add(std::move(s));
    }
    const BvhAggregate bvh(soup.prims);
    int hits = 0;
    for (int i = 0; i < 20000; ++i) {
      const Sphere& target = *spheres[i % spheres.size()];
      Ray ray{Vec3{offset} + Vec3{u(rng), u(rng), u(rng)} * 12, Vec3{g(rng), g(rng), g(rng)}};
      if (i % 3 == 1) ray.o = target.center() + ray.d * (target.radius() / length(ray.d) * 0.5f);
      if (i % 3 == 2) {  // leaving the surface, as a bounce does
        const auto h = target.intersect({target.center() + ray.d * 100.0f, -ray.d});
        if (!h) continue;
        ray.o = target.center() + ray.d * 100.0f - ray.d * h->t;
      }
      std::optional<ShapeHit> best;
      const Sphere* which = nullptr;
      for (const Sphere* s : spheres) {
        Ray r2 = ray;
        if (best) r2.tMax = best->t;
        if (auto h = s->intersect(r2)) best = h, which = s;
      }
      const auto hit = bvh.intersect(ray);
      ASSERT_EQ(bool(hit), bool(best)) << "ray " << i;
      EXPECT_EQ(bvh.occluded(ray), bool(best)) << "ray " << i;
      if (!hit) continue;
      ++hits;
      EXPECT_EQ(hit->shapeHit.t, best->t) << "ray " << i;
      EXPECT_EQ(hit->primitive->shape, which) << "ray " << i;
    }
    EXPECT_GT(hits, 8000);
  }
}

// Metaball groups are bounded shapes of the top level like any other: among spheres,
// triangles and a plane, twenty groups (some overlapping, one inside another's box) must give
// the brute-force loop's nearest hits and occlusion answers.
TEST(Bvh, AgreesWithBruteForceWithMetaballGroups) {
  Soup soup(100, 1000, true, 12);
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> u(-10, 10), spread(-1.5f, 1.5f), radius(0.4f, 1.2f);
  for (int k = 0; k < 20; ++k) {
    const Vec3 c{u(rng), u(rng), u(rng)};
    std::vector<Metaballs::Ball> balls;
    for (int i = 0; i < 40; ++i)
      balls.push_back({c + Vec3{spread(rng), spread(rng), spread(rng)}, radius(rng), 1});
    soup.add(std::make_unique<Metaballs>(std::move(balls), 0.4f, Metaballs::Kernel::kQuartic));
  }
  expectAgreement(soup.prims, 14, 6000);
}

TEST(Bvh, CoincidentPrimitivesAndTinyScenes) {
  Soup same(0, 0, false, 0);
  for (int i = 0; i < 100; ++i)
    same.add(std::make_unique<Sphere>(Vec3{1, 2, 3}, 1));  // one centroid
  const BvhAggregate bvh(same.prims);
  expectInvariants(bvh, same.prims);
  expectAgreement(same.prims, 4, 2000);
  const Soup one(1, 0, false, 5);
  expectAgreement(one.prims, 6, 2000);
  const BvhAggregate empty(std::vector<Primitive>{});
  EXPECT_FALSE(empty.intersect({{0, 0, 0}, {0, 0, 1}}));
}

TEST(Bvh, NonFiniteRaysMiss) {
  Soup soup(50, 50, false, 7);
  // Every kind of bounded shape: a mesh, an instance of it (whose ray is transformed) and a
  // metaball group, all around the origin where the rays below start.
  const MeshShape mesh(makeSphereMesh({0, 0, 0}, 2, 500));
  soup.add(std::make_unique<Instance>(mesh, Transform::scale({1, 2, 3})));
  soup.add(std::make_unique<MeshShape>(makeSphereMesh({0, 0, 0}, 1, 500)));
  soup.add(std::make_unique<Metaballs>(std::vector<Metaballs::Ball>{{{0, 0, 0}, 3, 1}}, 0.5f,
                                       Metaballs::Kernel::kQuartic));
  const BvhAggregate bvh(soup.prims);
  ASSERT_TRUE(bvh.intersect(Ray{{0, 0, 0}, {0, 0, 1}}));  // the finite ray does hit
  const float nan = std::nanf(""), inf = kInfinity;
  for (const Ray& r :
       {Ray{{nan, 0, 0}, {0, 0, 1}}, Ray{{0, 0, 0}, {inf, 0, 1}}, Ray{{0, 0, 0}, {0, nan, 1}},
        Ray{{0, 0, -inf}, {0, 0, 1}}, Ray{{0, 0, 0}, {nan, nan, nan}}}) {
    EXPECT_FALSE(bvh.intersect(r));
    EXPECT_FALSE(bvh.occluded(r));
  }
}

TEST(Bvh, RayInAFacePlaneOfABoxStillFindsItsHit) {
  // Each triangle has an edge in a face plane of its box; a ray in that plane (one direction
  // component 0, origin on the face) gives 0·∞ = NaN in the slab test, yet hits the edge.
  struct Case {
    std::vector<Vec3> corners;
    Ray ray;
  };
  const Case cases[] = {
      {{{0, 0, 0}, {0, 1, 0}, {1, 0, 1}}, {{0, 0.5f, -1}, {0, 0, 1}}},  // plane x = 0
      {{{0, 0, 0}, {1, 0, 0}, {0, 1, 1}}, {{0.5f, -1, 0}, {0, 1, 0}}},  // plane z = 0
      {{{0, 1, 0}, {1, 1, 0}, {0, 0, 1}}, {{0.5f, 1, -1}, {0, 0, 1}}},  // plane y = 1 (high face)
  };
  for (const Case& c : cases) {
    Soup soup(0, 0, false, 0);
    auto mesh = std::make_shared<TriangleMesh>();
    mesh->positions = c.corners;
    mesh->indices = {0, 1, 2};
    soup.add(std::make_unique<Triangle>(mesh, 0));
    const BvhAggregate bvh(soup.prims);
    ASSERT_TRUE(LinearAggregate(soup.prims).intersect(c.ray));
    const auto hit = bvh.intersect(c.ray);
    ASSERT_TRUE(hit);
    EXPECT_FLOAT_EQ(hit->shapeHit.t, 1.0f);
    EXPECT_TRUE(bvh.occluded(c.ray));
  }
}

// The mesh tree's watertight test against the lecture's Möller–Trumbore on the same triangle.
// `triangleOf` maps the reference's primitives, in order, to the mesh's triangle indices.
void expectSameHit(const ShapeHit& tree, const LinearAggregate& reference, const Hit& hit,
                   const std::vector<uint32_t>& triangleOf, int ray) {
  const auto prims = reference.primitives();
  const size_t slot = size_t(std::find(prims.begin(), prims.end(), hit.primitive) - prims.begin());
  ASSERT_LT(slot, triangleOf.size());
  EXPECT_EQ(tree.index, triangleOf[slot]) << "ray " << ray;
  // Relative to t, and to the coordinates' scale (about 10 here) for hits near the ray's origin.
  EXPECT_NEAR(tree.t, hit.shapeHit.t, 1e-5f * (hit.shapeHit.t + 1)) << "ray " << ray;
  EXPECT_NEAR(tree.u, hit.shapeHit.u, 1e-4f) << "ray " << ray;
  EXPECT_NEAR(tree.v, hit.shapeHit.v, 1e-4f) << "ray " << ray;
}

TEST(Bvh, AgreesWithBruteForceOnTheStanfordBunny) {
  const std::filesystem::path file = KOUSEN_SHARED_DIR "/data/meshes/stanford-bunny.obj";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "../shared/data is not present";
  const MeshFile obj = readObj(file);
  obj.mesh->apply(Transform::scale(Vec3{60}));  // the bunny is ~0.15 units; fill the ray box
  Material m;
  std::vector<std::unique_ptr<Shape>> shapes;
  std::vector<Primitive> prims;
  std::vector<uint32_t> triangleOf;
  for (uint32_t t = 0; t < obj.mesh->triangleCount(); ++t) {
    if (obj.mesh->isDegenerate(t)) continue;
    shapes.push_back(std::make_unique<Triangle>(obj.mesh, t));
    prims.push_back({shapes.back().get(), &m});
    triangleOf.push_back(t);
  }
  const BvhAggregate bvh(prims);
  expectInvariants(bvh, prims);
  expectAgreement(prims, 8, 1500);
  // And the mesh as one shape with its eight-wide tree and watertight triangle test: the same
  // nearest triangle, t and (u, v), ray by ray, up to the rounding of two different formulas.
  const MeshShape shape(obj.mesh);
  const LinearAggregate reference(prims);
  std::mt19937 rng(31);
  std::normal_distribution<float> g;
  int hits = 0;
  for (int i = 0; i < 1500; ++i) {
    const Vec3 o = Vec3{g(rng), g(rng), g(rng)} * 8.0f;
    const Ray ray{o, (i % 2 ? Vec3{g(rng), g(rng), g(rng)} : Vec3{g(rng), 6 + g(rng), g(rng)} - o)};
    const auto a = shape.intersect(ray);
    const auto b = reference.intersect(ray);
    ASSERT_EQ(bool(a), bool(b)) << "ray " << i;
    EXPECT_EQ(shape.occluded(ray), bool(b)) << "ray " << i;
    if (a) {
      ++hits;
      expectSameHit(*a, reference, *b, triangleOf, i);
    }
  }
  EXPECT_GT(hits, 200);
}

TEST(MeshShape, BottomLevelTreeAgreesWithTriangleByTriangle) {
  // A mesh as one shape (its own BVH, packed triangles) against each triangle as a shape
  // tested one by one; degenerate triangles are left out but keep their indices.
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(-10, 10), s(-1, 1);
  auto mesh = std::make_shared<TriangleMesh>();
  for (uint32_t i = 0; i < 5000; ++i) {
    const Vec3 c{u(rng), u(rng), u(rng)};
    for (int k = 0; k < 3; ++k) mesh->positions.push_back(c + Vec3{s(rng), s(rng), s(rng)});
    if (i % 100 == 0) mesh->positions.back() = mesh->positions[mesh->positions.size() - 2];
    for (int k = 0; k < 3; ++k) mesh->indices.push_back(3 * i + k);
  }
  const MeshShape shape(mesh);
  EXPECT_EQ(shape.degenerateCount(), 50u);
  Material m;
  std::vector<std::unique_ptr<Shape>> owned;
  std::vector<Primitive> prims;
  std::vector<uint32_t> triangleOf;
  for (uint32_t t = 0; t < mesh->triangleCount(); ++t) {
    owned.push_back(std::make_unique<Triangle>(mesh, t));
    prims.push_back({owned.back().get(), &m});
    triangleOf.push_back(t);
  }
  const LinearAggregate reference(prims);
  std::normal_distribution<float> g;
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    Ray ray{{u(rng), u(rng), u(rng)}, {g(rng), g(rng), g(rng)}};
    if (i % 3 == 0) ray.tMax = std::abs(u(rng));
    const auto a = shape.intersect(ray);
    const auto b = reference.intersect(ray);
    ASSERT_EQ(bool(a), bool(b)) << "ray " << i;
    EXPECT_EQ(shape.occluded(ray), bool(b)) << "ray " << i;
    if (!a) continue;
    ++hits;
    expectSameHit(*a, reference, *b, triangleOf, i);
    // The index names the triangle that was hit: its surface lies at the hit point.
    const SurfaceInteraction si = shape.surface(ray, *a, true);
    EXPECT_LT(length(si.p - ray.at(a->t)), 1e-3f) << "ray " << i;
  }
  EXPECT_GT(hits, 2000);
}

// The eight-wide tree's packets are filled leaf by leaf in parallel and the degenerate
// triangles are found in parallel: with two workers the tree must answer exactly as with one,
// and the shape's box is that of the triangles with area.
TEST(MeshShape, ParallelBuildAnswersLikeTheSequentialOne) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(-50, 50), s(-1, 1);
  auto mesh = std::make_shared<TriangleMesh>();
  Bounds3 box;
  for (uint32_t i = 0; i < 60000; ++i) {
    const Vec3 c{u(rng), u(rng), u(rng)};
    for (int k = 0; k < 3; ++k) mesh->positions.push_back(c + Vec3{s(rng), s(rng), s(rng)});
    if (i % 97 == 0) {  // degenerate, and far outside the rest: it must not widen the box
      for (int k = 1; k <= 3; ++k) mesh->positions.end()[-k] = Vec3{1e4f, 0, 0};
    } else {
      for (int k = 1; k <= 3; ++k) box.extend(mesh->positions.end()[-k]);
    }
    for (int k = 0; k < 3; ++k) mesh->indices.push_back(3 * i + k);
  }
  std::optional<MeshShape> one, two;
  withWorkers(1, [&] { one.emplace(mesh); });
  withWorkers(2, [&] { two.emplace(mesh); });
  EXPECT_EQ(two->degenerateCount(), one->degenerateCount());
  EXPECT_EQ(two->degenerateCount(), 619u);
  EXPECT_TRUE(two->bounds().lo == box.lo && two->bounds().hi == box.hi);
  EXPECT_EQ(two->memoryBytes(), one->memoryBytes());
  std::normal_distribution<float> g;
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Ray ray{{u(rng), u(rng), u(rng)}, {g(rng), g(rng), g(rng)}};
    const auto a = one->intersect(ray), b = two->intersect(ray);
    ASSERT_EQ(bool(a), bool(b)) << "ray " << i;
    EXPECT_EQ(one->occluded(ray), two->occluded(ray)) << "ray " << i;
    if (!a) continue;
    ++hits;
    ASSERT_TRUE(a->t == b->t && a->index == b->index && a->u == b->u && a->v == b->v)
        << "ray " << i;
  }
  EXPECT_GT(hits, 5000);
}

// The distance along the ray to the plane of a mesh triangle, in double.
double planeDistance(const TriangleMesh& mesh, uint32_t triangle, const Ray& ray) {
  double e1[3]{}, e2[3]{}, c[3]{};
  for (int a = 0; a < 3; ++a) {
    const double v0 = mesh.positions[mesh.indices[3 * triangle]][a];
    e1[a] = mesh.positions[mesh.indices[3 * triangle + 1]][a] - v0;
    e2[a] = mesh.positions[mesh.indices[3 * triangle + 2]][a] - v0;
    c[a] = v0 - ray.o[a];
  }
  const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
  return (n[0] * c[0] + n[1] * c[1] + n[2] * c[2]) /
         (n[0] * ray.d.x + n[1] * ray.d.y + n[2] * ray.d.z);
}

// Rays starting 1e-4 to 1e-2 from a triangle a thousand units from the origin: the float plane
// equation would get t only to about 1e-3 of itself there (the rounding of products of
// coordinate-sized terms); the closest hit's t is that of a double computation to within a
// float's rounding.
TEST(MeshShape, ClosestHitDistanceIsExactToFloatRounding) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 1), s(-1, 1);
  std::normal_distribution<float> g;
  auto mesh = std::make_shared<TriangleMesh>();
  std::vector<Ray> rays;
  for (uint32_t i = 0; i < 2000; ++i) {
    // Triangles on a 3-unit grid, so that each ray can only reach its own.
    const Vec3 corner = Vec3{1000} + Vec3{float(i % 10), float(i / 10 % 10), float(i / 100)} * 3;
    Vec3 v[3];
    for (Vec3& p : v) mesh->positions.push_back(p = corner + Vec3{u(rng), u(rng), u(rng)});
    for (int k = 0; k < 3; ++k) mesh->indices.push_back(3 * i + k);
    float a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vec3 q = v[0] + (v[1] - v[0]) * a + (v[2] - v[0]) * b;
    const Vec3 d = normalize(Vec3{g(rng), g(rng), g(rng)});
    rays.push_back({q - d * std::pow(10.0f, -4 + 2 * u(rng)), d});
  }
  const MeshShape shape(mesh);
  int hits = 0;
  for (const Ray& ray : rays) {
    const auto hit = shape.intersect(ray);
    if (!hit) continue;  // the point fell within rounding of an edge
    ++hits;
    const double t = planeDistance(*mesh, hit->index, ray);
    ASSERT_NEAR(hit->t, t, 2e-7 * t) << "triangle " << hit->index;
  }
  EXPECT_GT(hits, 1900);
}

// Centroids spread over a subnormal range: bins / extent overflows to infinity, which once
// turned centroids into NaN bin numbers (and a write far outside the bins). Such an axis counts
// as flat; the tree still holds every box once.
TEST(BvhTree, SubnormalCentroidExtentsBuild) {
  std::vector<Bounds3> boxes;
  for (int i = 0; i < 40; ++i) {
    const float x = float(i) * 1e-44f;  // subnormal steps
    boxes.push_back({Vec3{x, 0, float(i % 3)}, Vec3{x, 1, float(i % 3) + 1}});
  }
  const BvhTree tree(boxes, {.maxLeaf = 4, .packet = 4});
  std::vector<int> seen(boxes.size());
  for (const BvhTree::Node& n : tree.nodes())
    for (uint32_t k = n.offset; n.count && k < n.offset + n.count; ++k) ++seen[tree.order()[k]];
  for (size_t k = 0; k < boxes.size(); ++k) EXPECT_EQ(seen[k], 1) << "box " << k;
}

// Long slivers (12 units by 0.013, as in the dining room's mouldings) and rays starting 1e-3 to
// 5e-2 from a point well inside them: every ray hits, at the double-precision t. The sheared
// form's self-intersection bound (pbrt's) grows with the vertices' extent over the projected
// area and exceeded t for a quarter of these rays, which then went through.
TEST(MeshShape, RaysStartingNearLongSliversHitThem) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(0, 1);
  std::normal_distribution<float> g;
  int hits = 0, occluded = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const Vec3 a{-6 + u(rng), -1.17f + u(rng), -4.5f + u(rng)};
    const Vec3 along = normalize(Vec3{g(rng), g(rng), g(rng)}) * 12.0f;
    const Vec3 across = normalize(cross(along, Vec3{g(rng), g(rng), g(rng)})) * 0.013f;
    auto mesh = std::make_shared<TriangleMesh>();
    mesh->positions = {a, a + along, a + along + across};
    mesh->indices = {0, 1, 2};
    const MeshShape shape(mesh);
    // A point with barycentrics (0.3, 0.4, 0.3), and a ray towards it from 1e-3..5e-2 away.
    const Vec3 q = a * 0.3f + (a + along) * 0.4f + (a + along + across) * 0.3f;
    const Vec3 d = normalize(Vec3{g(rng), g(rng), g(rng)});
    const Ray ray{q - d * (0.001f + 0.049f * u(rng)), d};
    occluded += shape.occluded(ray);
    const auto hit = shape.intersect(ray);
    if (!hit) continue;
    ++hits;
    const double t = planeDistance(*mesh, 0, ray);
    EXPECT_NEAR(hit->t, t, 2e-7 * t) << "ray " << i;
  }
  EXPECT_EQ(hits, n);
  EXPECT_EQ(occluded, n);
}

TEST(BvhTree, PacketSizeMustBeAPowerOfTwo) {
  const std::vector<Bounds3> boxes(3, Bounds3{Vec3{0}, Vec3{1}});
  EXPECT_THROW(BvhTree(boxes, {.maxLeaf = 8, .packet = 3}), std::invalid_argument);
  EXPECT_NO_THROW(BvhTree(boxes, {.maxLeaf = 8, .packet = 8}));
}

TEST(MeshShape, RaysFromInsideAClosedSphereFarFromTheOriginDoNotEscape) {
  // A closed tessellated sphere of radius 1 centred at (148376, 1234, −223423), where a float
  // has only about 0.016 of resolution: every ray from inside must hit it (the issue allows a
  // leak rate of 2e-5).
  const Vec3 c{148376, 1234, -223423};
  const MeshShape sphere(makeSphereMesh(c, 1, 20000));
  std::mt19937 rng(21);
  std::normal_distribution<float> g;
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  const int rays = 200000;
  int escaped = 0;
  for (int i = 0; i < rays; ++i) {
    const Ray ray{c + Vec3{u(rng), u(rng), u(rng)}, Vec3{g(rng), g(rng), g(rng)}};
    escaped += !sphere.intersect(ray);
  }
  EXPECT_LE(escaped, int(rays * 2e-5)) << escaped << " of " << rays << " rays escaped";
}

// Rays through the shared diagonal of planar quads (exact integer corners far from the
// origin, where a float has 1/64 of resolution), from well off their plane: every ray crosses
// the quad, so one of its two triangles must report the hit. The watertight test decides a
// shared edge the same way from both triangles; the lecture's Möller–Trumbore, which tests
// each triangle on its own, lets some through (about 1e-4 here), so the case is not easy.
TEST(MeshShape, RaysThroughTheSharedEdgeOfTwoTrianglesDoNotSlipBetweenThem) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1), along(0.1f, 0.9f);
  const Vec3 c{148376, 1234, -223423};
  int rays = 0, escaped = 0, referenceEscaped = 0;
  for (int quad = 0; quad < 200; ++quad) {
    auto mesh = std::make_shared<TriangleMesh>();
    Vec3 p[4];
    for (int k = 0; k < 3; ++k)
      p[k] = c + Vec3{std::round(u(rng) * 8), std::round(u(rng) * 8), std::round(u(rng) * 8)};
    p[3] = p[1] + p[2] - p[0];  // exact: the quad is planar
    const Vec3 n = cross(p[1] - p[0], p[2] - p[0]);
    if (length(n) < 1) continue;  // (nearly) collinear corners
    mesh->positions = {p[0], p[1], p[2], p[3]};
    mesh->indices = {0, 1, 2, 2, 1, 3};
    const MeshShape shape(mesh);
    for (int i = 0; i < 2500; ++i) {
      const Vec3 target = p[1] + (p[2] - p[1]) * along(rng);
      const Vec3 o =
          target + normalize(n) * (u(rng) > 0 ? 5.0f : -5.0f) + Vec3{u(rng), u(rng), u(rng)} * 3.0f;
      const Ray ray{o, target - o};
      ++rays;
      escaped += !shape.intersect(ray) + !shape.occluded(ray);
      referenceEscaped +=
          !intersectTriangle(ray, p[0], p[1], p[2]) && !intersectTriangle(ray, p[2], p[1], p[3]);
    }
  }
  EXPECT_GT(rays, 300000);
  EXPECT_EQ(escaped, 0) << escaped << " of " << rays << " rays slipped through";
  EXPECT_GT(referenceEscaped, 0) << "the case has become too easy to tell anything";
  std::cout << "Möller–Trumbore lets " << referenceEscaped << " of the same " << rays
            << " rays through\n";
}

// Axis-aligned rays (direction components exactly ±0) along the faces and edges of the tree's
// boxes: walls of quads perpendicular to x, rays along x at the walls' edge coordinates. The
// box test must not cull a box the ray only touches; the answers are brute force's.
TEST(MeshShape, AxisAlignedRaysAlongBoxFacesFindTheirHits) {
  for (const float offset : {0.0f, 1e5f}) {
    auto mesh = std::make_shared<TriangleMesh>();
    for (int wall = 1; wall <= 40; ++wall)
      for (int j = 0; j < 4; ++j) {
        const float x = offset + float(wall), y = float(j % 2), z = float(j / 2) * 0.5f;
        const auto base = uint32_t(mesh->positions.size());
        for (const Vec2 c : {Vec2{0, 0}, Vec2{1, 0}, Vec2{0, 0.5f}, Vec2{1, 0.5f}})
          mesh->positions.push_back({x, y + c.x, z + c.y});
        for (uint32_t k : {0u, 1u, 2u, 2u, 1u, 3u}) mesh->indices.push_back(base + k);
      }
    const MeshShape shape(mesh);
    int hits = 0;
    for (const float y : {0.0f, 0.5f, 1.0f, 1.5f, 2.0f})
      for (const float z : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f})
        for (const float sy : {0.0f, -0.0f})
          for (const float dx : {1.0f, -1.0f}) {
            const Ray ray{{dx > 0 ? offset : offset + 41, y, z}, {dx, sy, -sy}};
            std::optional<ShapeHit> reference;
            for (uint32_t t = 0; t < mesh->triangleCount(); ++t) {
              const auto v = triangleVertices(*mesh, t);
              auto h = intersectTriangle(ray, v[0], v[1], v[2]);
              if (h && (!reference || h->t < reference->t)) reference = h;
            }
            const auto hit = shape.intersect(ray);
            ASSERT_EQ(bool(hit), bool(reference))
                << "offset " << offset << " y " << y << " z " << z;
            EXPECT_EQ(shape.occluded(ray), bool(reference));
            if (!hit) continue;
            ++hits;
            EXPECT_EQ(hit->t, reference->t) << "offset " << offset << " y " << y << " z " << z;
          }
    EXPECT_EQ(hits, 5 * 5 * 2 * 2);  // every ray is within the walls (y in [0, 2], z in [0, 1])
  }
}

// Instances of one mesh (its BVH shared) under non-uniform scales, rotations and translations,
// in the two-level BVH, against transformed copies of the mesh tested triangle by triangle.
TEST(Instance, AgreesWithTransformedCopiesTriangleByTriangle) {
  const auto mesh = makeSphereMesh({0.2f, -0.1f, 0.3f}, 1, 1000, /*bumpy=*/true);
  const MeshShape base(mesh);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-6, 6), s(0.3f, 2.0f), angle(0, 360);
  Material m;
  std::vector<std::unique_ptr<Shape>> owned;
  std::vector<Primitive> instances, copies;
  std::vector<Vec3> centres;
  for (int k = 0; k < 6; ++k) {
    const Transform t = Transform::scale({s(rng), s(rng), k == 5 ? -s(rng) : s(rng)})
                            .then(Transform::rotate({u(rng), u(rng), u(rng)}, angle(rng)))
                            .then(Transform::translate({u(rng), u(rng), u(rng)}));
    owned.push_back(std::make_unique<Instance>(base, t));
    instances.push_back({owned.back().get(), &m});
    centres.push_back(t.point({0.2f, -0.1f, 0.3f}));
    auto copy = std::make_shared<TriangleMesh>(*mesh);
    copy->apply(t);
    for (uint32_t i = 0; i < copy->triangleCount(); ++i) {
      owned.push_back(std::make_unique<Triangle>(copy, i));
      copies.push_back({owned.back().get(), &m});
    }
  }
  const BvhAggregate bvh(instances);
  const LinearAggregate reference(copies);
  std::normal_distribution<float> g;
  int hits = 0, disagreements = 0;
  const int rays = 10000;
  for (int i = 0; i < rays; ++i) {
    // Half the rays aimed near an instance's centre, half in random directions.
    const Vec3 o{u(rng) * 2, u(rng) * 2, u(rng) * 2};
    Ray ray{o, i % 2 ? centres[i % 6] + Vec3{g(rng), g(rng), g(rng)} * 0.5f - o
                     : Vec3{g(rng), g(rng), g(rng)}};
    if (i % 3 == 0) ray.tMax = std::abs(u(rng)) * 2;
    const auto a = bvh.intersect(ray), b = reference.intersect(ray);
    EXPECT_EQ(bvh.occluded(ray), bool(a)) << "ray " << i;
    // Rounding differs between the two (the ray is transformed, not the mesh): a ray through an
    // edge may find the neighbour, a grazing one may miss. Nothing else may differ.
    const auto sameTriangle = [&] {  // copy k's triangle i is copies[k · N + i]
      const size_t k =
          size_t(std::find_if(instances.begin(), instances.end(),
                              [&](const Primitive& p) { return p.shape == a->primitive->shape; }) -
                 instances.begin());
      return copies[k * mesh->triangleCount() + a->shapeHit.index].shape == b->primitive->shape;
    };
    if (bool(a) != bool(b) || (a && !sameTriangle())) {
      ++disagreements;
      continue;
    }
    if (!a) continue;
    ++hits;
    EXPECT_NEAR(a->shapeHit.t, b->shapeHit.t, 1e-4f * b->shapeHit.t) << "ray " << i;
    const SurfaceInteraction sa = a->surface(ray, true), sb = b->surface(ray, true);
    EXPECT_LT(length(sa.p - sb.p), 1e-4f * (1 + length(sb.p))) << "ray " << i;
    EXPECT_GT(dot(sa.ng, sb.ng), 0.9999f) << "ray " << i;  // orientation kept, mirrored too
    EXPECT_GT(dot(sa.ns, sb.ns), 0.999f) << "ray " << i;
  }
  EXPECT_GT(hits, rays / 10);
  EXPECT_LE(disagreements, rays / 1000) << disagreements << " of " << rays;
}

}  // namespace
}  // namespace kousen
