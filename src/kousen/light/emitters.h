#pragma once

#include <optional>
#include <unordered_map>
#include <vector>

#include "kousen/accel/aggregate.h"
#include "kousen/material/material.h"
#include "kousen/math/guided_cdf.h"
#include "kousen/math/rgb.h"

namespace kousen {

// The scene's emissive surfaces, for light sampling: each emissive part of each primitive (a
// mesh's triangles one by one) is an emitter, chosen in proportion to its area × the luminance
// of its emission. Both integrators draw from it: the path tracer for next-event estimation,
// the Whitted integrator for soft shadows. A sphere seen from outside is sampled uniformly in
// the cone of directions it subtends (no sample lands on its far side, and the density is the
// same across its disc); a triangle that looks large from the receiver uniformly in its solid
// angle; any other emitter uniformly by area.
class Emitters {
 public:
  explicit Emitters(const Aggregate& aggregate);

  size_t size() const { return emitters_.size(); }
  bool empty() const { return emitters_.empty(); }

  struct Sample {
    Vec3 p;        // the point on the emitter
    Vec3 wi;       // unit direction from the receiver to it
    float dist2;   // squared distance
    Rgb radiance;  // emitted towards the receiver
    float pdf;     // solid-angle density at the receiver of having drawn it
  };
  // One point of one emitter seen from `from`; nothing when it faces away or is degenerate.
  // With few emitters u.x both chooses the emitter and, rescaled to the chosen one's share,
  // places the point (as Cycles does): a pixel's stratified pairs then stay stratified over
  // all the emitters together, e.g. both triangles of a quad light. With many, the rescaled
  // value would keep too few bits, and uChoice chooses instead.
  std::optional<Sample> sample(const Vec3& from, const Vec2& u, float uChoice) const;
  bool usesChoice() const { return emitters_.size() > kReuseUpTo; }  // whether uChoice counts
  // The solid-angle density with which sample() would draw the point `hit` of part `part` of
  // `primitive` from `from` (0 for surfaces that are not emitters).
  float pdf(const Primitive* primitive, uint32_t part, const Vec3& from,
            const SurfaceInteraction& hit) const;

 private:
  struct Emitter {
    const Primitive* primitive;
    uint32_t part;
    const Material* material;
    float area;
    std::optional<std::array<Vec3, 3>> triangle;
    Vec3 normal;  // a triangle's unit normal: the distance test costs one dot product
    std::optional<Spherical> sphere;
  };
  // The cone a sphere emitter subtends from `from`, when `from` is outside it: its axis (unit,
  // towards the centre), its distance to the centre, and 1 − cos of its half-angle.
  struct Cone {
    Vec3 axis;
    float distance, oneMinusCos;
  };
  static std::optional<Cone> cone(const Spherical& s, const Vec3& from);
  // The solid angle of a triangle emitter from `from` when it is to be sampled by solid angle;
  // 0 when by area.
  static double sampledSolidAngle(const Emitter& em, const Vec3& from,
                                  std::array<Vec3, 3>* directions = nullptr);
  float choice(uint32_t e) const { return cdf_[e] - cdf_.lower(e); }

  // Up to this many, u.x chooses: 24-bit uniform values keep at least 18 bits after rescaling
  // to one of 64 equal shares.
  static constexpr size_t kReuseUpTo = 64;
  std::vector<Emitter> emitters_;
  GuidedCdf cdf_;  // of the emitters' power, ending at 1
  std::unordered_map<const Primitive*, std::unordered_map<uint32_t, uint32_t>> index_;
};

}  // namespace kousen
