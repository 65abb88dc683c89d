#include "kousen/scene/validate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace kousen {

namespace {

template <class S>
concept Described = requires(const S& s) {
  s.at;
};

// "'a', 'b'" or "none".
std::string listOf(const std::set<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += fmt::format("{}'{}'", list.empty() ? "" : ", ", n);
  return list.empty() ? "none" : list;
}

std::string suggestion(const std::string& name, const std::set<std::string>& names) {
  const std::vector<std::string_view> candidates(names.begin(), names.end());
  const auto guess = closestName(name, candidates);
  return guess ? fmt::format(" (did you mean '{}'?)", *guess) : "";
}

// Every number of a scene, from whichever reader: larger ones would overflow when squared in
// single precision.
void checkMagnitude(const Origin& at, float v) {
  if (!std::isfinite(v) || std::abs(v) > kMaxMagnitude)
    at.fail(fmt::format("expected a finite number of magnitude at most 1e18, got {}", v));
}
void checkMagnitude(const Origin& at, const Vec3& v) {
  for (int i = 0; i < 3; ++i) checkMagnitude(at.at(size_t(i)), v[i]);
}

void checkRange(const Origin& at, float v, const Range& r) {
  checkMagnitude(at, v);
  if (r.loOpen ? !(v > r.lo) : !(v >= r.lo))
    at.fail(fmt::format("must be {} {}, got {}", r.loOpen ? ">" : "≥", r.lo, v));
  if (!(v <= r.hi)) at.fail(fmt::format("must be ≤ {}, got {}", r.hi, v));
}

class Validator {
  // Checks each key a struct lists against what the list says of it.
  struct Fields {
    Validator& v;
    const Origin& at;
    template <class T, class... C>
    void operator()(std::string_view key, const T& field, const C&... c) const {
      v.check(at.child(key), field, c...);
    }
  };

 public:
  Validator(const SceneDescription& scene, const Limits& limits) : limits_(limits) {
    if (scene.materials)
      for (const auto& [name, unused] : *scene.materials) materials_.insert(name);
    if (scene.meshes)
      for (const auto& [name, unused] : *scene.meshes) meshes_.insert(name);
  }

  // Values without a constraint of their own.
  template <class T>
  void check(const Origin&, const T&) {}

  template <class T, class... C>
  void check(const Origin& at, const std::optional<T>& v, const C&... c) {
    if (v) check(at, *v, c...);
  }

  template <class T, class... C>
  void check(const Origin& at, const std::vector<T>& v, const C&... c) {
    for (size_t i = 0; i < v.size(); ++i) check(at.at(i), v[i], c...);
  }

  template <class T>
  void check(const Origin& at, const Named<T>& v) {
    for (const auto& [name, value] : v) check(at.child(name), value);
  }

  template <class... Ts>
  void check(const Origin&, const std::variant<Ts...>& v) {
    std::visit([&](const auto& alternative) { check(alternative.at, alternative); }, v);
  }

  template <Described S>
  void check(const Origin&, const S& s) {
    S::fields(s, Fields{*this, s.at});
    relations(s);
  }

  void check(const Origin& at, float v) { checkMagnitude(at, v); }
  void check(const Origin& at, float v, const Range& r) { checkRange(at, v, r); }
  void check(const Origin& at, const Vec2& v) {
    checkMagnitude(at.at(0), v.x);
    checkMagnitude(at.at(1), v.y);
  }
  void check(const Origin& at, const Vec3& v) { checkMagnitude(at, v); }
  void check(const Origin& at, const Vec3& v, NonZero) {
    checkMagnitude(at, v);
    if (!(dot(v, v) > 0)) at.fail("must not be the zero vector");
  }

  void check(const Origin& at, int64_t v, const Limited& l) {
    const int limit = limits_.*l.limit;
    if (v > limit)
      at.fail(fmt::format("{} is past the limit of {}; {}", v, limit, Limits::hint(l.name)));
    if (v < l.lo) at.fail(fmt::format("must be between {} and {}, got {}", l.lo, limit, v));
  }

  // Colours are never negative; fractions of light passed on are at most 1.
  void check(const Origin& at, const Colour& c, const Range& r = kNonNegative) {
    if (c.grey) return checkRange(at, c.rgb.r, r);
    for (int i = 0; i < 3; ++i)
      if (!(c.rgb[i] >= 0 && c.rgb[i] <= r.hi))
        at.at(size_t(i)).fail(
            r.hi == kMaxMagnitude
                ? fmt::format("colour components must be ≥ 0, got {}", c.rgb[i])
                : fmt::format("must be between 0 and {}, got {}", r.hi, c.rgb[i]));
  }

  void check(const Origin& at, const MaterialRef& m) {
    if (const auto* inline_ = std::get_if<MaterialDesc>(&m.ref)) return check(at, *inline_);
    const std::string& name = std::get<std::string>(m.ref);
    if (!materials_.contains(name))
      m.at.fail(fmt::format("unknown material '{}'{} (defined: {})", name,
                            suggestion(name, materials_), listOf(materials_)));
  }

  void check(const Origin&, const TransformStep& t) {
    if (const auto* s = std::get_if<ScaleStep>(&t.step)) {
      const Vec3 v = s->factors;
      checkMagnitude(t.at.child("scale"), v);
      if (v.x == 0 || v.y == 0 || v.z == 0)
        t.at.child("scale").fail("scale factors must not be zero");
    } else if (const auto* r = std::get_if<RotateStep>(&t.step)) {
      check(r->at, *r);
    } else if (const auto* d = std::get_if<TranslateStep>(&t.step)) {
      checkMagnitude(t.at.child("translate"), d->offset);
    } else if (const auto* m = std::get_if<MatrixStep>(&t.step)) {
      const Origin matrix = t.at.child("matrix");
      for (size_t r = 0; r < 4; ++r)
        for (size_t c = 0; c < 4; ++c) checkMagnitude(matrix.at(r).at(c), m->m.m[r][c]);
      const auto& row = m->m.m[3];
      if (row[0] != 0 || row[1] != 0 || row[2] != 0 || row[3] != 1)
        matrix.at(3).fail("the bottom row of an affine matrix must be [0, 0, 0, 1]");
      Matrix4 inv;
      if (!m->m.inverse(&inv)) matrix.fail("the matrix is singular");
    }
  }

 private:
  // What one struct's values say of each other; most have nothing.
  template <class S>
  void relations(const S&) {}

  void relations(const CameraDesc& c) {
    if (c.lookAt.has_value() == c.view.has_value())
      c.at.fail("give exactly one of 'look_at' (a point) and 'view' (the view vector V)");
    const Vec3 view = c.view ? *c.view : *c.lookAt - c.eye;
    if (!(dot(view, view) > 0))
      c.at.child("look_at").fail("look_at equals eye: the view direction is undefined");
    const Vec3 up = c.up.value_or(Vec3{0, 1, 0});
    if (!(length(cross(normalize(up), normalize(view))) > 1e-6f)) {
      if (c.up) c.at.child("up").fail("up is parallel to the view direction");
      c.at.fail("the view direction is vertical: give an 'up' vector not parallel to it");
    }
    if (c.fov && c.screen) c.at.fail("give at most one of 'fov' and 'screen'");
  }

  void relations(const ScreenDesc& s) {
    // right < left mirrors the image left to right (pbrt's left-handed cameras).
    if (!(s.right != s.left)) s.at.child("right").fail("right must differ from left");
    if (!(s.top > s.bottom)) s.at.child("top").fail("top must be greater than bottom");
  }

  void relations(const MaterialDesc& m) {
    if (m.eta.has_value() != m.k.has_value()) m.at.fail("a conductor needs both 'eta' and 'k'");
    if (m.eta) {
      if (m.reflect) m.at.child("reflect").fail("a conductor's reflectance comes from eta and k");
      if (!(minComponent(m.eta->rgb) > 0)) m.at.child("eta").fail("must be > 0");
    }
  }

  void relations(const CheckerDesc& c) {
    if (c.colours && c.colours->size() != 2)
      c.at.child("colours").fail(fmt::format("expected 2 colours, got {}", c.colours->size()));
  }

  static void attenuation(const Origin& at, const std::optional<Colour>& a) {
    if (a && !(maxComponent(a->rgb) > 0))
      at.child("attenuation").fail("attenuation coefficients must not all be zero");
  }
  void relations(const PointLightDesc& l) { attenuation(l.at, l.attenuation); }
  void relations(const SpotLightDesc& l) {
    attenuation(l.at, l.attenuation);
    if (l.innerAngle) checkRange(l.at.child("inner_angle"), *l.innerAngle, Range{0, l.angle});
  }

  void relations(const TriangleDesc& t) {
    auto three = [&](const char* key, size_t n, const char* what) {
      if (n != 3) t.at.child(key).fail(fmt::format("expected 3 {}, got {}", what, n));
    };
    three("vertices", t.vertices.size(), "vertices");
    if (t.normals) three("normals", t.normals->size(), "normals");
    if (t.uvs) three("uvs", t.uvs->size(), "uvs");
  }

  void relations(const MeshDesc& m) {
    if (m.positions.has_value() == m.file.has_value())
      m.at.fail("a mesh needs exactly one of 'file' and 'positions'");
    if (!m.positions) return;
    const size_t p = m.positions->size();
    if (p % 3 || p == 0) m.at.child("positions").fail("expected x, y, z for each vertex");
    const size_t vertices = p / 3;
    const Origin indices = m.at.child("indices");
    if (!m.indices) m.at.fail("missing required key 'indices'");
    if (m.indices->size() % 3 || m.indices->empty())
      indices.fail("expected three vertex indices per triangle");
    for (size_t i = 0; i < m.indices->size(); ++i)
      if ((*m.indices)[i] >= vertices)
        indices.at(i).fail(
            fmt::format("vertex {} does not exist: the mesh has {}", (*m.indices)[i], vertices));
    if (m.normals && m.normals->size() != 3 * vertices)
      m.at.child("normals").fail(
          fmt::format("expected a normal for each of the {} vertices", vertices));
    if (m.uvs && m.uvs->size() != 2 * vertices)
      m.at.child("uvs").fail(fmt::format("expected u, v for each of the {} vertices", vertices));
  }

  void relations(const InstanceDesc& i) {
    if (!meshes_.contains(i.of))
      i.at.child("of").fail(fmt::format("no mesh named '{}' in \"meshes\"{} (defined: {})", i.of,
                                        suggestion(i.of, meshes_), listOf(meshes_)));
    // In between, the stretch would pass through zero: the object would flatten.
    if (i.transformEnd &&
        makeTransform(*i.transformEnd).swapsHandedness() !=
            makeTransform(i.transform.value_or(TransformDesc{})).swapsHandedness())
      i.at.child("transform_end")
          .fail("mirrors space where 'transform' does not (or the other way round)");
  }

  void relations(const MetaballsDesc& m) {
    if (m.balls.empty()) m.at.child("balls").fail("a metaball group needs at least one ball");
    float positive = 0;
    for (const BallDesc& b : m.balls) {
      const float strength = b.strength.value_or(1.0f);
      if (strength == 0) b.at.child("strength").fail("must not be zero");
      positive += std::max(0.0f, strength);
    }
    if (positive < m.threshold)
      m.at.child("threshold")
          .fail(fmt::format(
              "the balls' positive strengths add up to {}: the field can never reach {}", positive,
              m.threshold));
  }

  void relations(const CylinderDesc& c) {
    if (c.p0 == c.p1) c.at.child("p1").fail("equals p0: the cylinder has no axis");
  }

  void relations(const DiskDesc& d) {
    if (d.innerRadius && !(*d.innerRadius < d.radius))
      d.at.child("inner_radius")
          .fail(fmt::format("must be < radius ({}), got {}", d.radius, *d.innerRadius));
  }

  void relations(const BoxDesc& b) {
    for (int a = 0; a < 3; ++a)
      if (!(b.min[a] < b.max[a]))
        b.at.child("max").fail(fmt::format("must exceed min on every axis; on {} it is {} ≤ {}",
                                           "xyz"[a], b.max[a], b.min[a]));
  }

  const Limits& limits_;
  std::set<std::string> materials_, meshes_;
};

}  // namespace

void validate(const SceneDescription& scene, const Limits& limits) {
  Validator(scene, limits).check(scene.at, scene);
}

}  // namespace kousen
