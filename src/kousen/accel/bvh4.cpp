#include "kousen/accel/bvh4.h"

#include <algorithm>
#include <cmath>

namespace kousen {

namespace {

using V4 = Bvh4::V4;
using M4 = Bvh4::M4;

inline V4 splat(float v) { return V4{v, v, v, v}; }
inline V4 select(M4 m, V4 a, V4 b) { return m ? a : b; }
inline int bits(M4 m) { return (m[0] & 1) | (m[1] & 2) | (m[2] & 4) | (m[3] & 8); }
inline V4 vabs(V4 v) { return select(v < 0, -v, v); }

// The four children's entry distances (+inf where missed), as enterBox computes them.
inline V4 enterBoxes(const Bvh4::Node& n, const V4 o[3], const V4 invD[3], float tMax) {
  V4 enter = splat(0), exit = splat(tMax);
  const V4 widen = splat(1 + 2 * gamma(3));
  for (int a = 0; a < 3; ++a) {
    V4 t0 = (n.lo[a] - o[a]) * invD[a], t1 = (n.hi[a] - o[a]) * invD[a];
    const M4 swap = t0 > t1;
    const V4 lo = select(swap, t1, t0), hi = select(swap, t0, t1) * widen;
    enter = select(lo > enter, lo, enter);
    exit = select(hi < exit, hi, exit);
  }
  return select(enter <= exit, enter, splat(kInfinity));
}

struct Lanes {
  V4 t, u, v;
  int valid;
};

// Möller–Trumbore on four triangles, lane by lane exactly intersectTriangleEdges.
inline Lanes intersect4(const Bvh4::Packet& p, const V4 o[3], const V4 d[3], float tMax) {
  const V4 T[3] = {o[0] - p.p0[0], o[1] - p.p0[1], o[2] - p.p0[2]};
  const V4* v1 = p.v1;
  const V4* v2 = p.v2;
  const V4 P[3] = {d[1] * v2[2] - d[2] * v2[1], d[2] * v2[0] - d[0] * v2[2],
                   d[0] * v2[1] - d[1] * v2[0]};
  const V4 det = P[0] * v1[0] + P[1] * v1[1] + P[2] * v1[2];
  const V4 invDet = splat(1) / det;
  const V4 u = (T[0] * P[0] + T[1] * P[1] + T[2] * P[2]) * invDet;
  const V4 Q[3] = {T[1] * v1[2] - T[2] * v1[1], T[2] * v1[0] - T[0] * v1[2],
                   T[0] * v1[1] - T[1] * v1[0]};
  const V4 v = (d[0] * Q[0] + d[1] * Q[1] + d[2] * Q[2]) * invDet;
  const V4 t = (v2[0] * Q[0] + v2[1] * Q[1] + v2[2] * Q[2]) * invDet;
  const V4 aT[3] = {vabs(T[0]), vabs(T[1]), vabs(T[2])};
  const V4 a1[3] = {vabs(v1[0]), vabs(v1[1]), vabs(v1[2])};
  const V4 crossAbs[3] = {aT[1] * a1[2] + aT[2] * a1[1], aT[2] * a1[0] + aT[0] * a1[2],
                          aT[0] * a1[1] + aT[1] * a1[0]};
  const V4 bound =
      splat(gamma(7)) *
      (vabs(v2[0]) * crossAbs[0] + vabs(v2[1]) * crossAbs[1] + vabs(v2[2]) * crossAbs[2]) *
      vabs(invDet);
  const M4 ok = (det != 0) & (u >= 0) & (u <= 1) & (v >= 0) & (u + v <= 1) & (t > 0) &
                (t < splat(tMax)) & (t > bound);
  return {t, u, v, bits(ok)};
}

}  // namespace

Bvh4::Bvh4(const TriangleMesh& mesh, const std::vector<uint32_t>& triangles) {
  if (triangles.empty()) return;
  std::vector<Bounds3> boxes;
  boxes.reserve(triangles.size());
  for (uint32_t t : triangles) {
    Bounds3 b;
    for (int k = 0; k < 3; ++k) b.extend(mesh.positions[mesh.indices[3 * t + k]]);
    boxes.push_back(b);
  }
  const BvhTree tree(boxes, {.maxLeaf = 8, .packet = 4});
  nodes_.reserve(tree.nodes().size() / 2 + 1);
  packets_.reserve(triangles.size() / 3 + 1);
  nodes_.push_back({});
  collapse(tree, triangles, mesh, 0, 0);
}

void Bvh4::collapse(const BvhTree& tree, const std::vector<uint32_t>& triangles,
                    const TriangleMesh& mesh, uint32_t binaryNode, uint32_t into) {
  const auto& bin = tree.nodes();
  // Up to four children: open the largest inner child until there are four (or only leaves).
  std::vector<uint32_t> kids;
  if (bin[binaryNode].count) {
    kids.push_back(binaryNode);  // a tree that is a single leaf
  } else {
    kids = {binaryNode + 1, bin[binaryNode].offset};
    while (kids.size() < 4) {
      int best = -1;
      float bestArea = -1;
      for (int i = 0; i < int(kids.size()); ++i) {
        const BvhTree::Node& k = bin[kids[i]];
        if (k.count) continue;
        const Vec3 e = k.bounds.hi - k.bounds.lo;
        const float area = e.x * e.y + e.y * e.z + e.z * e.x;
        if (area > bestArea) bestArea = area, best = i;
      }
      if (best < 0) break;
      const uint32_t open = kids[best];
      kids[best] = open + 1;
      kids.push_back(bin[open].offset);
    }
  }
  Node node{};
  for (int a = 0; a < 3; ++a) node.lo[a] = splat(kInfinity), node.hi[a] = splat(-kInfinity);
  for (int i = 0; i < 4; ++i) node.child[i] = 0, node.packets[i] = 0;
  node.children = uint8_t(kids.size());
  for (size_t i = 0; i < kids.size(); ++i) {
    const BvhTree::Node& k = bin[kids[i]];
    for (int a = 0; a < 3; ++a) node.lo[a][i] = k.bounds.lo[a], node.hi[a][i] = k.bounds.hi[a];
    if (k.count) {
      node.child[i] = ~int32_t(packets_.size());
      node.packets[i] = uint8_t((k.count + 3) / 4);
      for (uint32_t first = k.offset; first < k.offset + k.count; first += 4) {
        Packet p{};
        for (uint32_t lane = 0; lane < 4 && first + lane < k.offset + k.count; ++lane) {
          const uint32_t t = triangles[tree.order()[first + lane]];
          const Vec3& p0 = mesh.positions[mesh.indices[3 * t]];
          const Vec3 v1 = mesh.positions[mesh.indices[3 * t + 1]] - p0;
          const Vec3 v2 = mesh.positions[mesh.indices[3 * t + 2]] - p0;
          for (int a = 0; a < 3; ++a)
            p.p0[a][lane] = p0[a], p.v1[a][lane] = v1[a], p.v2[a][lane] = v2[a];
          p.index[lane] = t;
        }
        packets_.push_back(p);
      }
    } else {
      node.child[i] = int32_t(nodes_.size());
      nodes_.push_back({});
    }
  }
  nodes_[into] = node;
  for (size_t i = 0; i < kids.size(); ++i)
    if (!bin[kids[i]].count) collapse(tree, triangles, mesh, kids[i], uint32_t(node.child[i]));
}

std::optional<ShapeHit> Bvh4::intersect(const Ray& ray) const {
  if (nodes_.empty() || !isFinite(ray.o) || !isFinite(ray.d)) return std::nullopt;
  const V4 o[3] = {splat(ray.o.x), splat(ray.o.y), splat(ray.o.z)};
  const V4 d[3] = {splat(ray.d.x), splat(ray.d.y), splat(ray.d.z)};
  const V4 invD[3] = {splat(1 / ray.d.x), splat(1 / ray.d.y), splat(1 / ray.d.z)};
  float tMax = ray.tMax;
  std::optional<ShapeHit> best;
  struct Entry {
    int32_t child;
    uint8_t packets;
    float t;
  };
  Entry stack[256];
  int top = 0;
  stack[top++] = {0, 0, 0};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.t > tMax) continue;
    if (e.packets) {  // a leaf
      for (uint32_t k = 0; k < e.packets; ++k) {
        const Packet& p = packets_[size_t(~e.child) + k];
        const Lanes l = intersect4(p, o, d, tMax);
        for (int mask = l.valid; mask; mask &= mask - 1) {
          const int lane = __builtin_ctz(mask);
          if (l.t[lane] < tMax) {
            tMax = l.t[lane];
            best = ShapeHit{l.t[lane], l.u[lane], l.v[lane], p.index[lane]};
          }
        }
      }
      continue;
    }
    const Node& n = nodes_[size_t(e.child)];
    const V4 enter = enterBoxes(n, o, invD, tMax);
    // Push the children that were entered, farthest first, so the nearest is visited next.
    Entry hits[4];
    int count = 0;
    for (int i = 0; i < n.children; ++i) {
      if (!(enter[i] < kInfinity)) continue;
      Entry c{n.child[i], n.packets[i], enter[i]};
      int j = count++;
      while (j > 0 && hits[j - 1].t < c.t) hits[j] = hits[j - 1], --j;  // descending t
      hits[j] = c;
    }
    for (int i = 0; i < count; ++i) stack[top++] = hits[i];
  }
  return best;
}

bool Bvh4::occluded(const Ray& ray) const {
  if (nodes_.empty() || !isFinite(ray.o) || !isFinite(ray.d)) return false;
  const V4 o[3] = {splat(ray.o.x), splat(ray.o.y), splat(ray.o.z)};
  const V4 d[3] = {splat(ray.d.x), splat(ray.d.y), splat(ray.d.z)};
  const V4 invD[3] = {splat(1 / ray.d.x), splat(1 / ray.d.y), splat(1 / ray.d.z)};
  struct Entry {
    int32_t child;
    uint8_t packets;
  };
  Entry stack[256];
  int top = 0;
  stack[top++] = {0, 0};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.packets) {
      for (uint32_t k = 0; k < e.packets; ++k)
        if (intersect4(packets_[size_t(~e.child) + k], o, d, ray.tMax).valid) return true;
      continue;
    }
    const Node& n = nodes_[size_t(e.child)];
    const V4 enter = enterBoxes(n, o, invD, ray.tMax);
    for (int i = 0; i < n.children; ++i)
      if (enter[i] < kInfinity) stack[top++] = {n.child[i], n.packets[i]};
  }
  return false;
}

size_t Bvh4::memoryBytes() const {
  return nodes_.size() * sizeof(Node) + packets_.size() * sizeof(Packet);
}

}  // namespace kousen
