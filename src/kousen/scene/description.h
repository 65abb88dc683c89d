#pragma once
// What a scene says, as plain typed values: the one definition of the scene format between the
// readers (Kousen JSON, and through it pbrt-v4 and Mitsuba 3) and the builder (scene/builder.h).
// Every struct lists its keys once, in `fields`: the JSON reader, the JSON writer and validate()
// all walk that list, so a key is spelled in one place. A key that may be left out is an
// std::optional, so that reading and writing a file give it back as it was.
//
// Each struct carries its Origin, where it was written: messages about it, or about one of its
// keys (`at.child("radius")`), name the user's file and the place in it.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "kousen/geometry/metaballs.h"
#include "kousen/light/environment.h"
#include "kousen/material/material.h"
#include "kousen/math/rgb.h"
#include "kousen/math/transform.h"
#include "kousen/math/vec.h"
#include "kousen/sampling/filter.h"
#include "kousen/scene/limits.h"
#include "kousen/scene/scene.h"
#include "kousen/util/names.h"

namespace kousen {

struct Origin {
  std::string file;  // the scene file as the user named it
  std::string path;  // the JSON path within it, such as `objects[3].radius`; empty at the top

  Origin child(std::string_view key) const;
  Origin at(size_t index) const;
  [[noreturn]] void fail(const std::string& what) const;
};

// What `fields` may say of a key besides its type; validate() enforces it.
struct Range {  // numbers; for colours, each component
  float lo, hi;
  bool loOpen = false;
};
inline constexpr Range kPositive{0, kMaxMagnitude, true};
inline constexpr Range kNonNegative{0, kMaxMagnitude};
inline constexpr Range kFraction{0, 1};
struct NonZero {};  // vectors: not all zero
struct Limited {    // integers from `lo` up to a limit the user may raise (--limit)
  int lo;
  int Limits::*limit;
  std::string_view name;
};

// A colour: three numbers, or one for a grey (kept as written).
struct Colour {
  Rgb rgb;
  bool grey = false;
};

// The steps of a transform, applied in order.
struct ScaleStep {
  Vec3 factors;
  bool uniform = false;  // written as one number
};
struct RotateStep {
  Origin at;
  Vec3 axis;
  float degrees = 0;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("axis", s.axis, NonZero{});
    v("degrees", s.degrees);
  }
};
struct TranslateStep {
  Vec3 offset;
};
struct MatrixStep {
  Matrix4 m;
};
struct TransformStep {
  Origin at;
  std::variant<ScaleStep, RotateStep, TranslateStep, MatrixStep> step;
};
using TransformDesc = std::vector<TransformStep>;
Transform makeTransform(const TransformDesc& steps);

struct ScreenDesc {
  Origin at;
  float left = 0, right = 0, bottom = 0, top = 0, distance = 0;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("left", s.left);
    v("right", s.right);
    v("bottom", s.bottom);
    v("top", s.top);
    v("distance", s.distance, kPositive);
  }
};

struct CameraDesc {
  Origin at;
  Vec3 eye;
  std::optional<Vec3> lookAt, view, up;
  std::optional<float> fov;
  std::optional<ScreenDesc> screen;
  std::optional<float> aperture, focusDistance;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("eye", s.eye);
    v("look_at", s.lookAt);
    v("view", s.view, NonZero{});
    v("up", s.up, NonZero{});
    v("fov", s.fov, Range{0, 179.9f, true});
    v("screen", s.screen);
    v("aperture", s.aperture, kNonNegative);
    v("focus_distance", s.focusDistance, kPositive);
  }
};

// "tent", or {"type": "gaussian", "radius": 2}.
struct FilterDesc {
  Origin at;
  PixelFilter::Kind type = PixelFilter::Kind::kBox;
  std::optional<float> radius;
  bool named = false;  // written as the name alone
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("type", s.type);
    v("radius", s.radius, Range{0.5f, 8});
  }
};

struct ImageDesc {
  Origin at;
  std::optional<int64_t> width, height, spp;
  std::optional<FilterDesc> filter;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("width", s.width, Limited{1, &Limits::resolution, "resolution"});
    v("height", s.height, Limited{1, &Limits::resolution, "resolution"});
    v("spp", s.spp, Limited{1, &Limits::spp, "spp"});
    v("filter", s.filter);
  }
};

struct RenderDesc {
  Origin at;
  std::optional<IntegratorKind> integrator;
  std::optional<AcceleratorKind> accelerator;
  std::optional<int64_t> maxDepth;
  std::optional<float> minWeight;
  std::optional<uint64_t> seed;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("integrator", s.integrator);
    v("accelerator", s.accelerator);
    v("max_depth", s.maxDepth, Limited{0, &Limits::depth, "depth"});
    v("min_weight", s.minWeight, kFraction);
    v("seed", s.seed);
  }
};

// {"type": "checker", "scale": s, "colours": [even, odd]}
struct CheckerDesc {
  static constexpr std::string_view kType = "checker";
  Origin at;
  std::optional<float> scale;
  std::optional<std::vector<Colour>> colours;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("scale", s.scale, Range{0, 1e6f, true});
    v("colours", s.colours);
  }
};
// {"type": "image", "file": f}
struct ImageTextureDesc {
  static constexpr std::string_view kType = "image";
  Origin at;
  std::string file;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("file", s.file);
  }
};
using TextureDesc = std::variant<CheckerDesc, ImageTextureDesc>;

struct CoatDesc {
  Origin at;
  std::optional<float> ior, roughness;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("ior", s.ior, Range{1, 1e6f});
    v("roughness", s.roughness, kFraction);
  }
};

enum class MaterialType { kPhong };

struct MaterialDesc {
  Origin at;
  std::optional<MaterialType> type;
  std::optional<Colour> ambient, diffuse, specular;
  std::optional<float> shininess;
  // Fractions of light passed on: above 1 a branch would create light, and (1 − τ) turn negative.
  std::optional<Colour> reflect, transmit, transparency;
  std::optional<float> ior, roughness;
  std::optional<Distribution> distribution;
  std::optional<Colour> emission;
  std::optional<Material::Sides> emissionSides;
  std::optional<TextureDesc> texture;
  std::optional<Colour> eta, k;  // a conductor's complex index of refraction
  std::optional<CoatDesc> coat;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("type", s.type);
    v("ambient", s.ambient);
    v("diffuse", s.diffuse);
    v("specular", s.specular);
    v("shininess", s.shininess, Range{0, 1e6f});
    v("reflect", s.reflect, kFraction);
    v("transmit", s.transmit, kFraction);
    v("transparency", s.transparency, kFraction);
    v("ior", s.ior, Range{0, 1e6f, true});
    v("roughness", s.roughness, kFraction);
    v("distribution", s.distribution);
    v("emission", s.emission);
    v("emission_sides", s.emissionSides);
    v("texture", s.texture);
    v("eta", s.eta);
    v("k", s.k);
    v("coat", s.coat);
  }
};

// A material by name (from "materials"), or one written in place.
struct MaterialRef {
  Origin at;
  std::variant<std::string, MaterialDesc> ref;
};

struct PointLightDesc {
  static constexpr std::string_view kType = "point";
  Origin at;
  Vec3 position;
  Colour intensity;
  std::optional<Colour> attenuation;  // constant, linear and quadratic coefficients
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("position", s.position);
    v("intensity", s.intensity);
    v("attenuation", s.attenuation);
  }
};
struct SpotLightDesc {
  static constexpr std::string_view kType = "spot";
  Origin at;
  Vec3 position, direction;
  Colour intensity;
  std::optional<Colour> attenuation;
  float angle = 0;
  std::optional<float> innerAngle;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("position", s.position);
    v("direction", s.direction, NonZero{});
    v("intensity", s.intensity);
    v("attenuation", s.attenuation);
    v("angle", s.angle, Range{0, 180, true});
    v("inner_angle", s.innerAngle);
  }
};
struct DirectionalLightDesc {
  static constexpr std::string_view kType = "directional";
  Origin at;
  Vec3 direction;
  Colour intensity;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("direction", s.direction, NonZero{});
    v("intensity", s.intensity);
  }
};
using LightDesc = std::variant<PointLightDesc, SpotLightDesc, DirectionalLightDesc>;

// {"file": "sky.hdr", "scale": s}: an image around the scene.
struct EnvironmentDesc {
  Origin at;
  std::string file;
  std::optional<float> scale;
  std::optional<EnvironmentLayout> mapping;
  std::optional<TransformDesc> transform;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("file", s.file);
    v("scale", s.scale, Range{0, 1e9f});
    v("mapping", s.mapping);
    v("transform", s.transform);
  }
};

struct SphereDesc {
  static constexpr std::string_view kType = "sphere";
  Origin at;
  Vec3 center;
  std::optional<Vec3> centerEnd;  // where the centre is when the shutter closes
  float radius = 0;
  MaterialRef material;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("center", s.center);
    v("center_end", s.centerEnd);
    v("radius", s.radius, kPositive);
    v("material", s.material);
  }
};

struct PlaneDesc {
  static constexpr std::string_view kType = "plane";
  Origin at;
  Vec3 point, normal;
  MaterialRef material;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("point", s.point);
    v("normal", s.normal, NonZero{});
    v("material", s.material);
  }
};

struct TriangleDesc {
  static constexpr std::string_view kType = "triangle";
  Origin at;
  std::vector<Vec3> vertices;
  std::optional<std::vector<Vec3>> normals;
  std::optional<std::vector<Vec2>> uvs;
  MaterialRef material;
  std::optional<TransformDesc> transform;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("vertices", s.vertices);
    v("normals", s.normals, NonZero{});
    v("uvs", s.uvs);
    v("material", s.material);
    v("transform", s.transform);
  }
};

// A mesh from a file (OBJ, PLY, glTF, or a folder of them) or written in place ("positions":
// [x, y, z, ...], "indices": three per triangle, "normals" one per vertex, "uvs" two numbers
// per vertex).
struct MeshDesc {
  static constexpr std::string_view kType = "mesh";
  Origin at;
  std::optional<std::string> file;
  std::optional<std::vector<float>> positions;
  std::optional<std::vector<uint64_t>> indices;
  std::optional<std::vector<float>> normals, uvs;
  std::optional<MaterialRef> material;  // for every face, over the file's own
  std::optional<TransformDesc> transform;
  // Which side is the front (where emission leaves): the winding's, reversed, and/or turned
  // triangle by triangle to the vertex normals (pbrt's rule).
  std::optional<bool> reverseWinding, faceNormals;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("file", s.file);
    v("positions", s.positions);
    v("indices", s.indices);
    v("normals", s.normals);
    v("uvs", s.uvs);
    v("material", s.material);
    v("transform", s.transform);
    v("reverse_winding", s.reverseWinding);
    v("face_normals", s.faceNormals);
  }
};

// A mesh of "meshes" placed by a transform (moving when `transform_end` is given).
struct InstanceDesc {
  static constexpr std::string_view kType = "instance";
  Origin at;
  std::string of;
  std::optional<MaterialRef> material;
  std::optional<TransformDesc> transform, transformEnd;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("of", s.of);
    v("material", s.material);
    v("transform", s.transform);
    v("transform_end", s.transformEnd);
  }
};

struct BallDesc {
  Origin at;
  Vec3 center;
  float radius = 0;
  std::optional<float> strength;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("center", s.center);
    v("radius", s.radius, kPositive);
    v("strength", s.strength);
  }
};

struct MetaballsDesc {
  static constexpr std::string_view kType = "metaballs";
  Origin at;
  float threshold = 0;
  std::optional<Metaballs::Kernel> kernel;
  std::vector<BallDesc> balls;
  MaterialRef material;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("threshold", s.threshold, kPositive);
    v("kernel", s.kernel);
    v("balls", s.balls);
    v("material", s.material);
  }
};

// An open cylinder around the axis from p0 to p1; φ is measured from the x axis of the frame
// whose z is the axis (for an axis along +z, from +x as in pbrt).
struct CylinderDesc {
  static constexpr std::string_view kType = "cylinder";
  Origin at;
  Vec3 p0, p1;
  float radius = 0;
  std::optional<float> phiMax;  // degrees
  MaterialRef material;
  std::optional<TransformDesc> transform;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("p0", s.p0);
    v("p1", s.p1);
    v("radius", s.radius, kPositive);
    v("phi_max", s.phiMax, Range{0, 360, true});
    v("material", s.material);
    v("transform", s.transform);
  }
};

// A disk (an annulus with inner_radius, a sector with phi_max) facing along its normal.
struct DiskDesc {
  static constexpr std::string_view kType = "disk";
  Origin at;
  Vec3 center, normal;
  float radius = 0;
  std::optional<float> innerRadius, phiMax;
  MaterialRef material;
  std::optional<TransformDesc> transform;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("center", s.center);
    v("normal", s.normal, NonZero{});
    v("radius", s.radius, kPositive);
    v("inner_radius", s.innerRadius, kNonNegative);
    v("phi_max", s.phiMax, Range{0, 360, true});
    v("material", s.material);
    v("transform", s.transform);
  }
};

// The box between two corners (Mitsuba's cube: min [-1, -1, -1], max [1, 1, 1]).
struct BoxDesc {
  static constexpr std::string_view kType = "box";
  Origin at;
  Vec3 min, max;
  MaterialRef material;
  std::optional<TransformDesc> transform;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("min", s.min);
    v("max", s.max);
    v("material", s.material);
    v("transform", s.transform);
  }
};

using ObjectDesc = std::variant<SphereDesc, PlaneDesc, TriangleDesc, MeshDesc, InstanceDesc,
                                MetaballsDesc, CylinderDesc, DiskDesc, BoxDesc>;

// A list keyed by name, in the order written.
template <class T>
using Named = std::vector<std::pair<std::string, T>>;

struct SceneDescription {
  Origin at;
  // The files the reader read: the scene file and what it includes (not a key: the JSON
  // reader and writer do not see it).
  std::vector<std::filesystem::path> sources;
  CameraDesc camera;
  std::optional<ImageDesc> image;
  std::optional<RenderDesc> render;
  std::optional<Colour> background;
  std::optional<EnvironmentDesc> environment;
  std::optional<Colour> ambient;
  std::optional<Named<MaterialDesc>> materials;
  std::optional<std::vector<LightDesc>> lights;
  std::optional<Named<MeshDesc>> meshes;  // placed only by instances
  std::vector<ObjectDesc> objects;
  template <class S, class V>
  static void fields(S& s, V&& v) {
    v("camera", s.camera);
    v("image", s.image);
    v("render", s.render);
    v("background", s.background);
    v("environment", s.environment);
    v("ambient", s.ambient);
    v("materials", s.materials);
    v("lights", s.lights);
    v("meshes", s.meshes);
    v("objects", s.objects);
  }
};

// What the alternatives of a variant are called in messages ("unknown object type 'sphre'").
template <class V>
inline constexpr std::string_view kKindOf = "";
template <>
inline constexpr std::string_view kKindOf<ObjectDesc> = "object type";
template <>
inline constexpr std::string_view kKindOf<LightDesc> = "light type";
template <>
inline constexpr std::string_view kKindOf<TextureDesc> = "texture type";

// The names of the alternatives of a tagged variant, in order.
template <class V>
struct VariantNames;
template <class... Ts>
struct VariantNames<std::variant<Ts...>> {
  static constexpr std::array<std::string_view, sizeof...(Ts)> kAll{Ts::kType...};
};

template <>
struct Names<IntegratorKind> {
  static constexpr std::string_view kWhat = "integrator";
  static constexpr std::array<std::pair<std::string_view, IntegratorKind>, 2> kAll{
      {{"whitted", IntegratorKind::kWhitted}, {"path", IntegratorKind::kPath}}};
};
template <>
struct Names<AcceleratorKind> {
  static constexpr std::string_view kWhat = "accelerator";
  static constexpr std::array<std::pair<std::string_view, AcceleratorKind>, 2> kAll{
      {{"bvh", AcceleratorKind::kBvh}, {"linear", AcceleratorKind::kLinear}}};
};
template <>
struct Names<MaterialType> {
  static constexpr std::string_view kWhat = "material type";
  static constexpr std::array<std::pair<std::string_view, MaterialType>, 1> kAll{
      {{"phong", MaterialType::kPhong}}};
};
template <>
struct Names<Distribution> {
  static constexpr std::string_view kWhat = "distribution";
  static constexpr std::array<std::pair<std::string_view, Distribution>, 2> kAll{
      {{"ggx", Distribution::kGgx}, {"beckmann", Distribution::kBeckmann}}};
};
template <>
struct Names<Material::Sides> {
  using S = Material::Sides;
  static constexpr std::string_view kWhat = "side";
  static constexpr std::array<std::pair<std::string_view, S>, 3> kAll{
      {{"front", S::kFront}, {"back", S::kBack}, {"both", S::kBoth}}};
};
template <>
struct Names<EnvironmentLayout> {
  using L = EnvironmentLayout;
  static constexpr std::string_view kWhat = "mapping";
  static constexpr std::array<std::pair<std::string_view, L>, 2> kAll{
      {{"equirectangular", L::kEquirectangular}, {"equal-area", L::kEqualArea}}};
};
template <>
struct Names<Metaballs::Kernel> {
  using K = Metaballs::Kernel;
  static constexpr std::string_view kWhat = "kernel";
  static constexpr std::array<std::pair<std::string_view, K>, 2> kAll{
      {{"quartic", K::kQuartic}, {"wyvill", K::kWyvill}}};
};

}  // namespace kousen
