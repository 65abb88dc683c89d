#include "kousen/scene/scene_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "kousen/accel/bvh.h"
#include "kousen/accel/linear.h"
#include "kousen/accel/mesh_shape.h"
#include "kousen/geometry/instance.h"
#include "kousen/geometry/metaballs.h"
#include "kousen/geometry/plane.h"
#include "kousen/geometry/sphere.h"
#include "kousen/geometry/triangle.h"
#include "kousen/image/image_io.h"
#include "kousen/scene/json_node.h"
#include "kousen/scene/mesh_file.h"
#include "kousen/scene/mitsuba_import.h"
#include "kousen/scene/pbrt_import.h"
#include "kousen/util/error.h"

namespace kousen {

namespace {

class Loader {
 public:
  Loader(Scene& scene, std::filesystem::path baseDir, std::vector<std::string>* warnings,
         const Limits& limits)
      : scene_(scene),
        baseDir_(std::move(baseDir)),
        warnings_(warnings),
        limits_(limits),
        budget_(limits.memoryBytes) {
    scene_.settings.rayTreeBudget = limits.rayTree;
  }

  void load(const JsonNode& root) {
    root.allowKeys({"camera", "image", "render", "background", "environment", "ambient",
                    "materials", "lights", "meshes", "objects"});
    readCamera(root["camera"]);
    if (auto n = root.find("image")) readImage(*n);
    if (auto n = root.find("render")) readRender(*n);
    if (auto n = root.find("background")) scene_.background = n->colour();
    if (auto n = root.find("ambient")) scene_.ambient = n->colour();
    if (auto n = root.find("environment")) readEnvironment(*n);
    if (auto n = root.find("materials")) readMaterials(*n);
    if (auto n = root.find("lights"))
      for (size_t i = 0; i < n->size(); ++i) readLight((*n)[i]);
    if (auto n = root.find("meshes")) readMeshDefinitions(*n);
    const JsonNode objects = root["objects"];
    for (size_t i = 0; i < objects.size(); ++i) readObject(objects[i]);
    for (const auto& m : scene_.materials) scene_.hasShadowFilters |= !m->isOpaqueToShadows();
    if (scene_.settings.accelerator == AcceleratorKind::kBvh)
      scene_.aggregate = std::make_unique<BvhAggregate>(std::move(primitives_));
    else
      scene_.aggregate = std::make_unique<LinearAggregate>(std::move(primitives_));
  }

 private:
  void readCamera(const JsonNode& n) {
    n.allowKeys({"eye", "look_at", "view", "up", "fov", "screen", "aperture", "focus_distance"});
    CameraSpec& c = scene_.camera;
    c.eye = n["eye"].vec3();
    if (n.has("look_at") == n.has("view"))
      n.fail("give exactly one of 'look_at' (a point) and 'view' (the view vector V)");
    if (auto v = n.find("view")) {
      c.view = v->nonZeroVec3();
    } else {
      const JsonNode at = n["look_at"];
      c.view = at.vec3() - c.eye;
      if (!(dot(c.view, c.view) > 0))
        at.fail("look_at equals eye: the view direction is undefined");
    }
    if (auto u = n.find("up")) {
      c.up = u->nonZeroVec3();
      const float s = length(cross(normalize(c.up), normalize(c.view)));
      if (!(s > 1e-6f)) u->fail("up is parallel to the view direction");
    } else if (!(length(cross(normalize(c.up), normalize(c.view))) > 1e-6f)) {
      n.fail("the view direction is vertical: give an 'up' vector not parallel to it");
    }
    if (n.has("fov") && n.has("screen")) n.fail("give at most one of 'fov' and 'screen'");
    if (auto f = n.find("fov")) c.fovDegrees = f->numberInRange(0, 179.9f, true);
    if (auto s = n.find("screen")) {
      s->allowKeys({"left", "right", "bottom", "top", "distance"});
      ScreenWindow w{(*s)["left"].number(), (*s)["right"].number(), (*s)["bottom"].number(),
                     (*s)["top"].number(),
                     (*s)["distance"].numberInRange(0, JsonNode::kMaxMagnitude, true)};
      // right < left mirrors the image left to right (pbrt's left-handed cameras).
      if (!(w.right != w.left)) (*s)["right"].fail("right must differ from left");
      if (!(w.top > w.bottom)) (*s)["top"].fail("top must be greater than bottom");
      c.screen = w;
    }
    // Depth of field: a lens of this radius, focused (by default) on look_at.
    if (auto a = n.find("aperture"))
      c.lens.apertureRadius = a->numberInRange(0, JsonNode::kMaxMagnitude);
    c.lens.focusDistance = n.has("look_at") ? length(c.view) : 1;
    if (auto f = n.find("focus_distance"))
      c.lens.focusDistance = f->numberInRange(0, JsonNode::kMaxMagnitude, true);
  }

  void readImage(const JsonNode& n) {
    n.allowKeys({"width", "height", "spp", "filter"});
    RenderSettings& s = scene_.settings;
    if (auto v = n.find("width")) s.width = limited(*v, 1, limits_.resolution, "resolution");
    if (auto v = n.find("height")) s.height = limited(*v, 1, limits_.resolution, "resolution");
    if (auto v = n.find("spp")) s.spp = limited(*v, 1, limits_.spp, "spp");
    if (auto v = n.find("filter")) s.filter = readFilter(*v);
  }

  // "tent", or {"type": "gaussian", "radius": 2}; radii default to each filter's usual one.
  static PixelFilter readFilter(const JsonNode& n) {
    const bool named = n.json().is_string();
    if (!named) n.allowKeys({"type", "radius"});
    const JsonNode typeNode = named ? n : n["type"];
    const std::string type = typeNode.string();
    using K = PixelFilter::Kind;
    const std::pair<K, float> kinds[] = {
        {K::kBox, 0.5f}, {K::kTent, 1}, {K::kGaussian, 1.5f}, {K::kMitchell, 2}};
    for (const auto& [kind, radius] : kinds)
      if (type == PixelFilter::name(kind)) {
        const auto r = named ? std::nullopt : n.find("radius");
        return PixelFilter(kind, r ? r->numberInRange(0.5f, 8) : radius);
      }
    typeNode.fail(
        fmt::format("unknown filter '{}'; available: box, tent, gaussian, mitchell", type));
  }

  // An integer from `lo` up to a limit the user may raise: past it, the message says how.
  static int limited(const JsonNode& v, int lo, int limit, const char* name) {
    if (v.json().is_number_integer() && v.json().get<int64_t>() > limit)
      v.fail(fmt::format("{} is past the limit of {}; {}", v.json().get<int64_t>(), limit,
                         Limits::hint(name)));
    return v.integer(lo, limit);
  }

  void readRender(const JsonNode& n) {
    n.allowKeys({"integrator", "accelerator", "max_depth", "min_weight", "seed"});
    RenderSettings& s = scene_.settings;
    if (auto v = n.find("integrator")) {
      const std::string name = v->string();
      if (name == "whitted")
        s.integrator = IntegratorKind::kWhitted;
      else if (name == "path")
        s.integrator = IntegratorKind::kPath;
      else
        v->fail(fmt::format("unknown integrator '{}'; available: whitted, path", name));
    }
    if (auto v = n.find("accelerator")) {
      const std::string name = v->string();
      if (name == "bvh")
        s.accelerator = AcceleratorKind::kBvh;
      else if (name == "linear")
        s.accelerator = AcceleratorKind::kLinear;
      else
        v->fail(fmt::format("unknown accelerator '{}'; available: bvh, linear", name));
    }
    if (auto v = n.find("max_depth")) s.maxDepth = limited(*v, 0, limits_.depth, "depth");
    if (auto v = n.find("min_weight")) s.minWeight = v->numberInRange(0, 1);
    if (auto v = n.find("seed")) s.seed = v->unsignedInteger();
  }

  void readMaterials(const JsonNode& n) {
    n.expectObject();
    for (const auto& [name, unused] : n.json().items()) {
      auto m = readMaterial(n[name]);
      m->name = name;
      named_[name] = m.get();
      scene_.materials.push_back(std::move(m));
    }
  }

  std::unique_ptr<Material> readMaterial(const JsonNode& n) {
    n.allowKeys({"type", "ambient", "diffuse", "specular", "shininess", "reflect", "transmit",
                 "transparency", "ior", "roughness", "distribution", "emission", "emission_sides",
                 "texture", "eta", "k", "coat"});
    if (auto t = n.find("type"); t && t->string() != "phong")
      t->fail(fmt::format("unknown material type '{}'; available: phong", t->string()));
    auto m = std::make_unique<Material>();
    if (auto v = n.find("diffuse")) m->diffuse = v->colour();
    m->ambient = m->diffuse;
    if (auto v = n.find("ambient")) m->ambient = v->colour(), m->ambientFollowsDiffuse = false;
    if (auto v = n.find("texture")) m->texture = readTexture(*v);
    if (auto v = n.find("specular")) m->specular = v->colour();
    if (auto v = n.find("shininess")) m->shininess = v->numberInRange(0, 1e6f);
    // Fractions of light passed on: above 1 a branch would create light, and (1 − τ) turn negative.
    if (auto v = n.find("reflect")) m->reflect = v->colour(1);
    if (auto v = n.find("transmit")) m->transmit = v->colour(1);
    if (auto v = n.find("transparency")) m->transparency = v->colour(1);
    if (auto v = n.find("ior")) m->ior = v->numberInRange(0, 1e6f, true);
    if (auto v = n.find("roughness")) m->roughness = v->numberInRange(0, 1);
    if (auto v = n.find("distribution")) {
      const std::string d = v->string();
      if (d == "beckmann")
        m->distribution = Distribution::kBeckmann;
      else if (d != "ggx")
        v->fail(fmt::format("unknown distribution '{}'; available: ggx, beckmann", d));
    }
    if (n.has("eta") != n.has("k")) n.fail("a conductor needs both 'eta' and 'k'");
    if (n.has("eta")) {
      if (n.has("reflect")) n["reflect"].fail("a conductor's reflectance comes from eta and k");
      m->conductor = true;
      m->eta = n["eta"].colour(), m->k = n["k"].colour();
      if (!(std::min({m->eta.r, m->eta.g, m->eta.b}) > 0)) n["eta"].fail("must be > 0");
    }
    if (auto v = n.find("coat")) {
      v->allowKeys({"ior", "roughness"});
      m->coat.ior = v->has("ior") ? (*v)["ior"].numberInRange(1, 1e6f) : 1.5f;
      if (auto r = v->find("roughness")) m->coat.roughness = r->numberInRange(0, 1);
    }
    if (auto v = n.find("emission")) m->emission = v->colour();
    if (auto v = n.find("emission_sides")) {
      const std::string sides = v->string();
      if (sides == "front")
        m->emissionSides = Material::Sides::kFront;
      else if (sides == "back")
        m->emissionSides = Material::Sides::kBack;
      else if (sides == "both")
        m->emissionSides = Material::Sides::kBoth;
      else
        v->fail(fmt::format("unknown side '{}'; available: front, back, both", sides));
    }
    return m;
  }

  // {"file": "sky.hdr", "scale": s}: an equirectangular image around the scene.
  void readEnvironment(const JsonNode& n) {
    n.allowKeys({"file", "scale", "mapping", "transform"});
    const float scale = n.has("scale") ? n["scale"].numberInRange(0, 1e9f) : 1;
    const JsonNode file = n["file"];
    const std::string mapping = n.has("mapping") ? n["mapping"].string() : "equirectangular";
    if (mapping != "equirectangular" && mapping != "equal-area")
      n["mapping"].fail(
          fmt::format("unknown mapping '{}'; available: equirectangular, equal-area", mapping));
    Image image;
    try {
      image = kousen::readImage(baseDir_ / file.string());
    } catch (const InputError& e) {
      file.fail(e.what());
    }
    const bool equalArea = mapping == "equal-area";
    if (equalArea && image.width != image.height)
      file.fail(fmt::format("an equal-area map is square; this one is {} x {}", image.width,
                            image.height));
    // Resampled into the equirectangular layout when it is another or placed by a transform.
    if (equalArea || n.has("transform"))
      image = resampleToEquirect(
          image, equalArea ? EnvironmentLayout::kEqualArea : EnvironmentLayout::kEquirectangular,
          n.has("transform") ? readTransform(n["transform"]) : Transform(), image.height);
    scene_.environment = std::make_unique<EnvironmentMap>(std::move(image), scale);
  }

  // {"type": "checker", "scale": s, "colours": [even, odd]} or {"type": "image", "file": f}.
  std::shared_ptr<const Texture> readTexture(const JsonNode& n) {
    const std::string type = n["type"].string();
    if (type == "checker") {
      n.allowKeys({"type", "scale", "colours"});
      const float scale = n.has("scale") ? n["scale"].numberInRange(0, 1e6f, true) : 8;
      Rgb even{1.0f}, odd{0.0f};
      if (auto c = n.find("colours")) {
        if (c->size() != 2) c->fail(fmt::format("expected 2 colours, got {}", c->size()));
        even = (*c)[0].colour(), odd = (*c)[1].colour();
      }
      return std::make_shared<CheckerTexture>(even, odd, scale);
    }
    if (type == "image") {
      n.allowKeys({"type", "file"});
      const JsonNode file = n["file"];
      try {
        return std::make_shared<ImageTexture>(kousen::readImage(baseDir_ / file.string()));
      } catch (const InputError& e) {
        file.fail(e.what());
      }
    }
    n["type"].fail(fmt::format("unknown texture type '{}'; available: checker, image", type));
  }

  const Material* materialRef(const JsonNode& n) {
    if (n.json().is_string()) {
      const std::string name = n.string();
      auto it = named_.find(name);
      if (it == named_.end()) {
        std::string known;
        for (const auto& [k, unused] : named_)
          known += fmt::format("{}'{}'", known.empty() ? "" : ", ", k);
        n.fail(fmt::format("unknown material '{}' (defined: {})", name,
                           known.empty() ? "none" : known));
      }
      return it->second;
    }
    if (!n.json().is_object()) n.fail("expected a material name or an inline material object");
    auto m = readMaterial(n);
    m->name = n.path();
    scene_.materials.push_back(std::move(m));
    return scene_.materials.back().get();
  }

  void readLight(const JsonNode& n) {
    const std::string type = n["type"].string();
    auto attenuation = [&] {
      Vec3 att{1, 0, 0};
      if (auto a = n.find("attenuation")) {
        const Rgb c = a->colour();  // three non-negative coefficients
        att = {c.r, c.g, c.b};
        if (!(maxComponent(att) > 0)) a->fail("attenuation coefficients must not all be zero");
      }
      return att;
    };
    if (type == "point") {
      n.allowKeys({"type", "position", "intensity", "attenuation"});
      scene_.lights.push_back(std::make_unique<PointLight>(n["position"].vec3(),
                                                           n["intensity"].colour(), attenuation()));
    } else if (type == "spot") {
      n.allowKeys(
          {"type", "position", "direction", "intensity", "attenuation", "angle", "inner_angle"});
      const float outer = n["angle"].numberInRange(0, 180, true);
      const float inner = n.has("inner_angle") ? n["inner_angle"].numberInRange(0, outer) : outer;
      scene_.lights.push_back(
          std::make_unique<SpotLight>(n["position"].vec3(), n["direction"].nonZeroVec3(),
                                      n["intensity"].colour(), attenuation(), inner, outer));
    } else if (type == "directional") {
      n.allowKeys({"type", "direction", "intensity"});
      scene_.lights.push_back(std::make_unique<DirectionalLight>(n["direction"].nonZeroVec3(),
                                                                 n["intensity"].colour()));
    } else {
      n["type"].fail(
          fmt::format("unknown light type '{}'; available: point, spot, directional", type));
    }
  }

  Transform readTransform(const JsonNode& n) {
    Transform t;
    for (size_t i = 0; i < n.size(); ++i) {
      const JsonNode op = n[i];
      op.expectObject();
      if (op.json().size() != 1)
        op.fail(
            "each transform step is an object with exactly one of 'scale', 'rotate', "
            "'translate', 'matrix'");
      op.allowKeys({"scale", "rotate", "translate", "matrix"});
      if (auto s = op.find("scale")) {
        const Vec3 v = s->json().is_number() ? Vec3{s->number()} : s->vec3();
        if (v.x == 0 || v.y == 0 || v.z == 0) s->fail("scale factors must not be zero");
        t = t.then(Transform::scale(v));
      } else if (auto r = op.find("rotate")) {
        r->allowKeys({"axis", "degrees"});
        t = t.then(Transform::rotate((*r)["axis"].nonZeroVec3(), (*r)["degrees"].number()));
      } else if (auto d = op.find("translate")) {
        t = t.then(Transform::translate(d->vec3()));
      } else {
        const JsonNode m = op["matrix"];
        if (m.size() != 4) m.fail("expected 4 rows of 4 numbers");
        Matrix4 mat;
        for (size_t r = 0; r < 4; ++r) {
          if (m[r].size() != 4) m[r].fail("expected a row of 4 numbers");
          for (size_t c = 0; c < 4; ++c) mat.m[r][c] = m[r][c].number();
        }
        if (mat.m[3][0] != 0 || mat.m[3][1] != 0 || mat.m[3][2] != 0 || mat.m[3][3] != 1)
          m[3].fail("the bottom row of an affine matrix must be [0, 0, 0, 1]");
        Matrix4 inv;
        if (!mat.inverse(&inv)) m.fail("the matrix is singular");
        t = t.then(Transform(mat, inv));
      }
    }
    return t;
  }

  void readObject(const JsonNode& n) {
    const std::string type = n["type"].string();
    if (type == "sphere") {
      n.allowKeys({"type", "center", "center_end", "radius", "material"});
      const Vec3 c = n["center"].vec3();
      const float r = n["radius"].numberInRange(0, JsonNode::kMaxMagnitude, true);
      const Vec3 end = n.has("center_end") ? n["center_end"].vec3() : c;
      scene_.hasMotion |= end != c;
      add(std::make_unique<Sphere>(c, r, end), materialRef(n["material"]));
    } else if (type == "plane") {
      n.allowKeys({"type", "point", "normal", "material"});
      add(std::make_unique<Plane>(n["point"].vec3(), n["normal"].nonZeroVec3()),
          materialRef(n["material"]));
    } else if (type == "triangle") {
      readTriangle(n);
    } else if (type == "mesh") {
      readMesh(n);
    } else if (type == "instance") {
      readInstance(n);
    } else if (type == "metaballs") {
      readMetaballs(n);
    } else {
      n["type"].fail(fmt::format(
          "unknown object type '{}'; available: sphere, plane, triangle, mesh, instance, metaballs",
          type));
    }
  }

  void readTriangle(const JsonNode& n) {
    n.allowKeys({"type", "vertices", "normals", "uvs", "material", "transform"});
    auto mesh = std::make_shared<TriangleMesh>();
    const JsonNode vs = n["vertices"];
    if (vs.size() != 3) vs.fail(fmt::format("expected 3 vertices, got {}", vs.size()));
    for (size_t k = 0; k < 3; ++k) mesh->positions.push_back(vs[k].vec3());
    if (auto ns = n.find("normals")) {
      if (ns->size() != 3) ns->fail(fmt::format("expected 3 normals, got {}", ns->size()));
      for (size_t k = 0; k < 3; ++k) mesh->normals.push_back((*ns)[k].nonZeroVec3());
    }
    if (auto us = n.find("uvs")) {
      if (us->size() != 3) us->fail(fmt::format("expected 3 uvs, got {}", us->size()));
      for (size_t k = 0; k < 3; ++k) mesh->uvs.push_back((*us)[k].vec2());
    }
    mesh->indices = {0, 1, 2};
    if (auto t = n.find("transform")) mesh->apply(readTransform(*t));
    if (mesh->isDegenerate(0)) vs.fail("the triangle is degenerate (zero area)");
    add(std::make_unique<MeshShape>(std::move(mesh), placedTree()), materialRef(n["material"]));
  }

  void readMetaballs(const JsonNode& n) {
    n.allowKeys({"type", "threshold", "kernel", "balls", "material"});
    const float threshold = n["threshold"].numberInRange(0, JsonNode::kMaxMagnitude, true);
    Metaballs::Kernel kernel = Metaballs::Kernel::kQuartic;
    if (auto k = n.find("kernel")) {
      const std::string name = k->string();
      if (name == "wyvill")
        kernel = Metaballs::Kernel::kWyvill;
      else if (name != "quartic")
        k->fail(fmt::format("unknown kernel '{}'; available: quartic, wyvill", name));
    }
    const JsonNode list = n["balls"];
    if (list.size() == 0) list.fail("a metaball group needs at least one ball");
    std::vector<Metaballs::Ball> balls;
    float positive = 0;
    for (size_t i = 0; i < list.size(); ++i) {
      const JsonNode b = list[i];
      b.allowKeys({"center", "radius", "strength"});
      const float strength = b.has("strength") ? b["strength"].number() : 1.0f;
      if (strength == 0) b["strength"].fail("must not be zero");
      positive += std::max(0.0f, strength);
      balls.push_back({b["center"].vec3(),
                       b["radius"].numberInRange(0, JsonNode::kMaxMagnitude, true), strength});
    }
    if (positive < threshold)
      n["threshold"].fail(
          fmt::format("the balls' positive strengths add up to {}: the field can never reach {}",
                      positive, threshold));
    add(std::make_unique<Metaballs>(std::move(balls), threshold, kernel),
        materialRef(n["material"]));
  }

  // A mesh read from its file, with a material per face: the definition an object or an
  // instance places.
  struct MeshDefinition {
    std::shared_ptr<TriangleMesh> mesh;
    std::vector<const Material*> faces;
  };

  // "positions": [x, y, z, ...] and "indices" (three per triangle), optionally "normals" (one
  // per vertex) and "uvs" (two numbers per vertex): a mesh written in the scene itself.
  static MeshFile readInlineMesh(const JsonNode& n) {
    MeshFile m;
    m.mesh = std::make_shared<TriangleMesh>();
    auto triples = [](const JsonNode& a, size_t expected, const char* what) {
      a.expectArray();
      if (a.size() % 3 || (expected && a.size() != 3 * expected) || a.size() == 0)
        a.fail(expected ? fmt::format("expected {} for each of the {} vertices", what, expected)
                        : fmt::format("expected {} for each vertex", what));
      std::vector<Vec3> v;
      for (size_t i = 0; i < a.size(); i += 3)
        v.push_back({a[i].number(), a[i + 1].number(), a[i + 2].number()});
      return v;
    };
    m.mesh->positions = triples(n["positions"], 0, "x, y, z");
    const size_t vertices = m.mesh->positions.size();
    const JsonNode indices = n["indices"];
    indices.expectArray();
    if (indices.size() % 3 || indices.size() == 0)
      indices.fail("expected three vertex indices per triangle");
    for (size_t i = 0; i < indices.size(); ++i) {
      const uint64_t k = indices[i].unsignedInteger();
      if (k >= vertices)
        indices[i].fail(fmt::format("vertex {} does not exist: the mesh has {}", k, vertices));
      m.mesh->indices.push_back(uint32_t(k));
    }
    if (auto normals = n.find("normals")) m.mesh->normals = triples(*normals, vertices, "a normal");
    if (auto uvs = n.find("uvs")) {
      uvs->expectArray();
      if (uvs->size() != 2 * vertices)
        uvs->fail(fmt::format("expected u, v for each of the {} vertices", vertices));
      for (size_t i = 0; i < uvs->size(); i += 2)
        m.mesh->uvs.push_back({(*uvs)[i].number(), (*uvs)[i + 1].number()});
    }
    m.triangleMaterial.assign(m.mesh->triangleCount(), -1);
    return m;
  }

  static bool flag(const JsonNode& n, std::string_view key) {
    const auto v = n.find(key);
    if (!v) return false;
    if (!v->json().is_boolean()) v->fail("expected true or false");
    return v->json().get<bool>();
  }

  MeshDefinition readMeshFileNode(const JsonNode& n) {
    if (n.has("positions") == n.has("file"))
      n.fail("a mesh needs exactly one of 'file' and 'positions'");
    const JsonNode fileNode = n.has("file") ? n["file"] : n;
    MeshFile obj;
    if (n.has("positions")) {
      obj = readInlineMesh(n);
    } else {
      const std::filesystem::path path = baseDir_ / fileNode.string();
      reserveMemoryFor(path, fileNode);
      try {
        obj = readMeshFile(path, budget_ - std::min(budget_, scene_.geometryBytesEstimate));
      } catch (const InputError& e) {
        fileNode.fail(e.what());
      }
    }
    if (auto t = n.find("transform")) obj.mesh->apply(readTransform(*t));
    // Which side is the front (where emission leaves): the winding's, reversed, and/or turned
    // triangle by triangle to the vertex normals when there are any (pbrt's rule).
    TriangleMesh& mesh = *obj.mesh;
    auto swapWinding = [&](size_t t) {
      std::swap(mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]);
    };
    if (flag(n, "reverse_winding"))
      for (size_t t = 0; t < mesh.triangleCount(); ++t) swapWinding(t);
    if (flag(n, "face_normals") && !mesh.normals.empty())
      for (size_t t = 0; t < mesh.triangleCount(); ++t) {
        const uint32_t* i = &mesh.indices[3 * t];
        const Vec3 w = cross(mesh.positions[i[1]] - mesh.positions[i[0]],
                             mesh.positions[i[2]] - mesh.positions[i[0]]);
        if (dot(w, mesh.normals[i[0]] + mesh.normals[i[1]] + mesh.normals[i[2]]) < 0)
          swapWinding(t);
      }
    const Material* override = n.has("material") ? materialRef(n["material"]) : nullptr;
    std::vector<const Material*> fromFile;
    for (const Material& m : obj.materials) {
      scene_.materials.push_back(std::make_unique<Material>(m));
      fromFile.push_back(scene_.materials.back().get());
    }
    // One material per face: the object's, else the file's, else a grey default.
    std::vector<const Material*> faces(obj.mesh->triangleCount(), override);
    const Material* fallback = nullptr;
    for (size_t t = 0; t < faces.size(); ++t) {
      if (!faces[t] && obj.triangleMaterial[t] >= 0) faces[t] = fromFile[obj.triangleMaterial[t]];
      if (!faces[t]) {
        if (!fallback) {
          scene_.materials.push_back(std::make_unique<Material>());
          scene_.materials.back()->name = "default";
          scene_.materials.back()->ambient = scene_.materials.back()->diffuse;
          fallback = scene_.materials.back().get();
        }
        faces[t] = fallback;
      }
    }
    size_t degenerate = 0;
    for (uint32_t t = 0; t < obj.mesh->triangleCount(); ++t)
      degenerate += obj.mesh->isDegenerate(t);
    if (degenerate)
      warn(fmt::format("{}: {}: skipped {} degenerate triangle(s) of {}", fileNode.file(),
                       fileNode.path(), degenerate, obj.mesh->triangleCount()));
    for (auto& w : obj.warnings) warn(std::move(w));
    return {std::move(obj.mesh), std::move(faces)};
  }

  // A mesh shape with its BVH, placed where its primitive says, with its face materials:
  // `uniform` when all faces share one, else `parts` (kept alive by the scene).
  struct PlacedMesh {
    const Shape* shape;
    const Material* uniform;
    const Material* const* parts;
  };

  // A mesh placed directly goes into the scene's tree, triangle by triangle (the linear
  // aggregate, which has none, asks the mesh itself); an instanced one keeps a tree of its own.
  MeshShape::Tree placedTree() const {
    return scene_.settings.accelerator == AcceleratorKind::kBvh ? MeshShape::Tree::kInScene
                                                                : MeshShape::Tree::kOwn;
  }

  PlacedMesh buildMesh(MeshDefinition&& d, MeshShape::Tree tree) {
    auto shape = std::make_unique<MeshShape>(std::move(d.mesh), tree);
    const Material* first = d.faces[0];
    const bool uniform =
        std::all_of(d.faces.begin(), d.faces.end(), [&](const Material* m) { return m == first; });
    const Material* const* parts =
        uniform ? nullptr : scene_.partMaterials.emplace_back(std::move(d.faces)).data();
    const PlacedMesh placed{shape.get(), uniform ? first : nullptr, parts};
    scene_.shapes.push_back(std::move(shape));
    return placed;
  }

  void readMesh(const JsonNode& n) {
    n.allowKeys({"type", "file", "positions", "indices", "normals", "uvs", "material", "transform",
                 "reverse_winding", "face_normals"});
    MeshDefinition d = readMeshFileNode(n);
    if (scene_.settings.accelerator == AcceleratorKind::kLinear) {
      // The lecture's loop: every triangle an object of its own, tested by every ray.
      for (uint32_t t = 0; t < d.mesh->triangleCount(); ++t)
        if (!d.mesh->isDegenerate(t)) add(std::make_unique<Triangle>(d.mesh, t), d.faces[t]);
      return;
    }
    const PlacedMesh m = buildMesh(std::move(d), placedTree());
    primitives_.push_back({m.shape, m.uniform, m.parts});
  }

  // "meshes": {"name": {"file": ..., "material": ..., "transform": ...}}: read and given a BVH
  // once, placed only by instances.
  void readMeshDefinitions(const JsonNode& n) {
    n.expectObject();
    for (const auto& [name, unused] : n.json().items()) {
      const JsonNode d = n[name];
      d.allowKeys({"file", "positions", "indices", "normals", "uvs", "material", "transform",
                   "reverse_winding", "face_normals"});
      meshes_.emplace(name, buildMesh(readMeshFileNode(d), MeshShape::Tree::kOwn));
    }
  }

  void readInstance(const JsonNode& n) {
    n.allowKeys({"type", "of", "material", "transform", "transform_end"});
    const JsonNode of = n["of"];
    const std::string name = of.string();
    const auto it = meshes_.find(name);
    if (it == meshes_.end()) {
      std::string defined;
      for (const auto& [k, v] : meshes_) defined += (defined.empty() ? "'" : ", '") + k + "'";
      of.fail(fmt::format("no mesh named '{}' in \"meshes\" (defined: {})", name,
                          defined.empty() ? "none" : defined));
    }
    const PlacedMesh& m = it->second;
    const Transform toWorld = n.has("transform") ? readTransform(n["transform"]) : Transform();
    std::unique_ptr<Instance> shape;
    if (auto end = n.find("transform_end")) {
      const Transform toWorldEnd = readTransform(*end);
      // In between, the stretch would pass through zero: the object would flatten.
      if (toWorldEnd.swapsHandedness() != toWorld.swapsHandedness())
        end->fail("mirrors space where 'transform' does not (or the other way round)");
      shape = std::make_unique<Instance>(*m.shape, AnimatedTransform(toWorld, toWorldEnd));
      scene_.hasMotion = true;
    } else {
      shape = std::make_unique<Instance>(*m.shape, toWorld);
    }
    const Material* override = n.has("material") ? materialRef(n["material"]) : nullptr;
    primitives_.push_back(
        {shape.get(), override ? override : m.uniform, override ? nullptr : m.parts});
    scene_.shapes.push_back(std::move(shape));
  }

  // A mesh in memory (vertices, indices, the reader's bookkeeping, its BVH) takes at most about
  // this many times its file's size; text OBJ far less.
  static constexpr uint64_t kMeshBytesPerFileByte = 8;

  void reserveMemoryFor(const std::filesystem::path& path, const JsonNode& where) {
    std::error_code ec;
    uint64_t bytes = 0;
    if (std::filesystem::is_directory(path, ec)) {
      for (const auto& entry : std::filesystem::directory_iterator(path, ec))
        if (entry.is_regular_file(ec)) bytes += entry.file_size(ec);
    } else if (std::filesystem::is_regular_file(path, ec)) {
      bytes = std::filesystem::file_size(path, ec);
    }
    scene_.geometryBytesEstimate += bytes * kMeshBytesPerFileByte;
    if (scene_.geometryBytesEstimate > budget_)
      where.fail(fmt::format(
          "loading the meshes up to this one needs about {} MiB (estimated from their file sizes), "
          "more than the memory limit of {} MiB (--max-memory)",
          scene_.geometryBytesEstimate >> 20, budget_ >> 20));
  }

  void add(std::unique_ptr<Shape> shape, const Material* material) {
    primitives_.push_back({shape.get(), material});
    scene_.shapes.push_back(std::move(shape));
  }

  void warn(std::string message) {
    if (warnings_) warnings_->push_back(std::move(message));
  }

  Scene& scene_;
  std::filesystem::path baseDir_;
  std::vector<std::string>* warnings_;
  const Limits& limits_;
  uint64_t budget_;
  std::map<std::string, const Material*> named_;
  std::map<std::string, PlacedMesh> meshes_;
  std::vector<Primitive> primitives_;
};

std::pair<int, int> lineAndColumn(const std::string& text, size_t byte) {
  int line = 1, column = 1;
  for (size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

}  // namespace

Scene loadSceneFromText(const std::string& text, const std::string& fileName,
                        const std::filesystem::path& baseDir, std::vector<std::string>* warnings,
                        const Limits& limits) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text, nullptr, true, /*ignore_comments=*/false);
  } catch (const nlohmann::json::exception& e) {
    // parse_error knows the byte; other errors (a number too large for a double) do not.
    const size_t byte = dynamic_cast<const nlohmann::json::parse_error*>(&e)
                            ? static_cast<const nlohmann::json::parse_error&>(e).byte
                            : 0;
    if (byte == 0) {
      std::string what = e.what();
      if (auto space = what.find("] "); space != std::string::npos) what = what.substr(space + 2);
      throw InputError(fmt::format("{}: JSON error: {}", fileName, what));
    }
    const auto [line, column] = lineAndColumn(text, byte);
    std::string what = e.what();
    // nlohmann's message reads "[json.exception.parse_error.101] parse error at line L,
    // column C: <reason>"; keep the reason, the position is ours.
    if (auto colon = what.find(": "); colon != std::string::npos) what = what.substr(colon + 2);
    throw InputError(fmt::format("{}:{}:{}: JSON syntax error: {}", fileName, line, column, what));
  }
  return loadSceneFromJson(json, fileName, baseDir, warnings, limits);
}

Scene loadSceneFromJson(const nlohmann::json& json, const std::string& fileName,
                        const std::filesystem::path& baseDir, std::vector<std::string>* warnings,
                        const Limits& limits) {
  Scene scene;
  Loader(scene, baseDir, warnings, limits).load(JsonNode(json, "", fileName));
  return scene;
}

SceneFormat sceneFormatNamed(const std::string& name) {
  if (name == "auto") return SceneFormat::kAuto;
  if (name == "kousen") return SceneFormat::kKousen;
  if (name == "pbrt") return SceneFormat::kPbrt;
  if (name == "mitsuba") return SceneFormat::kMitsuba;
  throw InputError(
      fmt::format("unknown scene format '{}'; available: auto, kousen, pbrt, mitsuba", name));
}

SceneFormat sceneFormatOf(const std::filesystem::path& file, SceneFormat requested) {
  if (requested != SceneFormat::kAuto) return requested;
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".pbrt") return SceneFormat::kPbrt;
  if (ext == ".xml") return SceneFormat::kMitsuba;
  return SceneFormat::kKousen;
}

Scene loadScene(const std::filesystem::path& file, std::vector<std::string>* warnings,
                const Limits& limits, SceneFormat format) {
  switch (sceneFormatOf(file, format)) {
    case SceneFormat::kPbrt:
      return loadSceneFromJson(importPbrt(file, warnings), file.string() + " (imported from pbrt)",
                               file.parent_path(), warnings, limits);
    case SceneFormat::kMitsuba:
      return loadSceneFromJson(importMitsuba(file, warnings),
                               file.string() + " (imported from Mitsuba)", file.parent_path(),
                               warnings, limits);
    default:
      break;
  }
  checkReadableFile(file, "scene");
  std::ifstream in(file, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  if (text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);  // a UTF-8 byte order mark
  return loadSceneFromText(text, file.string(), file.parent_path(), warnings, limits);
}

}  // namespace kousen
