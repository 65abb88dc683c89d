#include "kousen/scene/builder.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <numbers>

#include "kousen/accel/bvh.h"
#include "kousen/accel/linear.h"
#include "kousen/accel/mesh_shape.h"
#include "kousen/geometry/box.h"
#include "kousen/geometry/cylinder.h"
#include "kousen/geometry/disk.h"
#include "kousen/geometry/instance.h"
#include "kousen/geometry/metaballs.h"
#include "kousen/geometry/plane.h"
#include "kousen/geometry/sphere.h"
#include "kousen/geometry/triangle.h"
#include "kousen/image/image_io.h"
#include "kousen/math/frame.h"
#include "kousen/scene/mesh_file.h"
#include "kousen/util/error.h"

namespace kousen {

namespace {

Rgb rgbOr(const std::optional<Colour>& c, Rgb otherwise) { return c ? c->rgb : otherwise; }

class Builder {
 public:
  Builder(Scene& scene, std::filesystem::path baseDir, std::vector<std::string>* warnings,
          const Limits& limits)
      : scene_(scene),
        baseDir_(std::move(baseDir)),
        warnings_(warnings),
        budget_(limits.memoryBytes) {
    scene_.settings.rayTreeBudget = limits.rayTree;
  }

  void build(const SceneDescription& d) {
    scene_.inputFiles = d.sources;
    camera(d.camera);
    if (d.image) image(*d.image);
    if (d.render) render(*d.render);
    scene_.background = rgbOr(d.background, scene_.background);
    scene_.ambient = rgbOr(d.ambient, scene_.ambient);
    if (d.environment) environment(*d.environment);
    if (d.materials)
      for (const auto& [name, m] : *d.materials) {
        auto made = material(m);
        made->name = name;
        named_[name] = made.get();
        scene_.materials.push_back(std::move(made));
      }
    if (d.lights)
      for (const LightDesc& l : *d.lights) std::visit([&](const auto& a) { light(a); }, l);
    if (d.meshes)
      for (const auto& [name, m] : *d.meshes)
        meshes_.emplace(name, placeMesh(readMesh(m), MeshShape::Tree::kOwn));
    for (const ObjectDesc& o : d.objects) std::visit([&](const auto& a) { object(a); }, o);
    for (const auto& m : scene_.materials) scene_.hasShadowFilters |= !m->isOpaqueToShadows();
    if (scene_.settings.accelerator == AcceleratorKind::kBvh)
      scene_.aggregate = std::make_unique<BvhAggregate>(std::move(primitives_));
    else
      scene_.aggregate = std::make_unique<LinearAggregate>(std::move(primitives_));
  }

 private:
  void camera(const CameraDesc& d) {
    CameraSpec& c = scene_.camera;
    c.eye = d.eye;
    c.view = d.view ? *d.view : *d.lookAt - d.eye;
    if (d.up) c.up = *d.up;
    c.fovDegrees = d.fov;
    if (const auto& s = d.screen)
      c.screen = ScreenWindow{s->left, s->right, s->bottom, s->top, s->distance};
    // Depth of field: a lens of this radius, focused (by default) on look_at.
    c.lens.apertureRadius = d.aperture.value_or(c.lens.apertureRadius);
    c.lens.focusDistance = d.focusDistance.value_or(d.lookAt ? length(c.view) : 1);
  }

  void image(const ImageDesc& d) {
    RenderSettings& s = scene_.settings;
    s.width = int(d.width.value_or(s.width));
    s.height = int(d.height.value_or(s.height));
    s.spp = int(d.spp.value_or(s.spp));
    if (const auto& f = d.filter)
      s.filter = PixelFilter(f->type, f->radius.value_or(PixelFilter::usualRadius(f->type)));
  }

  void render(const RenderDesc& d) {
    RenderSettings& s = scene_.settings;
    s.integrator = d.integrator.value_or(s.integrator);
    s.accelerator = d.accelerator.value_or(s.accelerator);
    s.maxDepth = int(d.maxDepth.value_or(s.maxDepth));
    s.minWeight = d.minWeight.value_or(s.minWeight);
    s.seed = d.seed.value_or(s.seed);
  }

  Image readImageAt(const std::string& file, const Origin& at) {
    try {
      scene_.inputFiles.push_back(baseDir_ / file);
      return kousen::readImage(baseDir_ / file);
    } catch (const InputError& e) {
      at.child("file").fail(e.what());
    }
  }

  void environment(const EnvironmentDesc& d) {
    Image image = readImageAt(d.file, d.at);
    const bool equalArea = d.mapping == EnvironmentLayout::kEqualArea;
    if (equalArea && image.width != image.height)
      d.at.child("file").fail(fmt::format("an equal-area map is square; this one is {} x {}",
                                          image.width, image.height));
    // Resampled into the equirectangular layout when it is another or placed by a transform.
    if (equalArea || d.transform)
      image = resampleToEquirect(
          image, equalArea ? EnvironmentLayout::kEqualArea : EnvironmentLayout::kEquirectangular,
          d.transform ? makeTransform(*d.transform) : Transform(), image.height);
    scene_.environment = std::make_unique<EnvironmentMap>(std::move(image), d.scale.value_or(1));
  }

  std::shared_ptr<const Texture> texture(const TextureDesc& d) {
    if (const auto* c = std::get_if<CheckerDesc>(&d)) {
      const Rgb even = c->colours ? (*c->colours)[0].rgb : Rgb{1.0f};
      const Rgb odd = c->colours ? (*c->colours)[1].rgb : Rgb{0.0f};
      return std::make_shared<CheckerTexture>(even, odd, c->scale.value_or(8));
    }
    const auto& image = std::get<ImageTextureDesc>(d);
    return std::make_shared<ImageTexture>(readImageAt(image.file, image.at));
  }

  std::unique_ptr<Material> material(const MaterialDesc& d) {
    auto m = std::make_unique<Material>();
    m->diffuse = rgbOr(d.diffuse, m->diffuse);
    m->ambient = rgbOr(d.ambient, m->diffuse);
    m->ambientFollowsDiffuse = !d.ambient;
    if (d.texture) m->texture = texture(*d.texture);
    m->specular = rgbOr(d.specular, m->specular);
    m->shininess = d.shininess.value_or(m->shininess);
    m->reflect = rgbOr(d.reflect, m->reflect);
    m->transmit = rgbOr(d.transmit, m->transmit);
    m->transparency = rgbOr(d.transparency, m->transparency);
    m->ior = d.ior.value_or(m->ior);
    m->roughness = d.roughness.value_or(m->roughness);
    m->distribution = d.distribution.value_or(m->distribution);
    if (d.eta) m->conductor = true, m->eta = d.eta->rgb, m->k = d.k->rgb;
    if (d.coat) {
      m->coat.ior = d.coat->ior.value_or(1.5f);
      m->coat.roughness = d.coat->roughness.value_or(0);
    }
    m->emission = rgbOr(d.emission, m->emission);
    m->emissionSides = d.emissionSides.value_or(m->emissionSides);
    return m;
  }

  const Material* material(const MaterialRef& ref) {
    if (const auto* name = std::get_if<std::string>(&ref.ref)) return named_.at(*name);
    auto m = material(std::get<MaterialDesc>(ref.ref));
    m->name = ref.at.path;
    scene_.materials.push_back(std::move(m));
    return scene_.materials.back().get();
  }

  static Vec3 attenuation(const std::optional<Colour>& a) {
    return a ? Vec3{a->rgb.r, a->rgb.g, a->rgb.b} : Vec3{1, 0, 0};
  }
  void light(const PointLightDesc& d) {
    scene_.lights.push_back(
        std::make_unique<PointLight>(d.position, d.intensity.rgb, attenuation(d.attenuation)));
  }
  void light(const SpotLightDesc& d) {
    scene_.lights.push_back(std::make_unique<SpotLight>(d.position, d.direction, d.intensity.rgb,
                                                        attenuation(d.attenuation),
                                                        d.innerAngle.value_or(d.angle), d.angle));
  }
  void light(const DirectionalLightDesc& d) {
    scene_.lights.push_back(std::make_unique<DirectionalLight>(d.direction, d.intensity.rgb));
  }

  void object(const SphereDesc& d) {
    const Vec3 end = d.centerEnd.value_or(d.center);
    scene_.hasMotion |= end != d.center;
    add(std::make_unique<Sphere>(d.center, d.radius, end), material(d.material));
  }

  void object(const PlaneDesc& d) {
    add(std::make_unique<Plane>(d.point, d.normal), material(d.material));
  }

  void object(const TriangleDesc& d) {
    auto mesh = std::make_shared<TriangleMesh>();
    mesh->positions = d.vertices;
    if (d.normals) mesh->normals = *d.normals;
    if (d.uvs) mesh->uvs = *d.uvs;
    mesh->indices = {0, 1, 2};
    if (d.transform) mesh->apply(makeTransform(*d.transform));
    if (mesh->isDegenerate(0))
      d.at.child("vertices").fail("the triangle is degenerate (zero area)");
    add(std::make_unique<MeshShape>(std::move(mesh), placedTree()), material(d.material));
  }

  void object(const MetaballsDesc& d) {
    std::vector<Metaballs::Ball> balls;
    for (const BallDesc& b : d.balls) balls.push_back({b.center, b.radius, b.strength.value_or(1)});
    add(std::make_unique<Metaballs>(std::move(balls), d.threshold,
                                    d.kernel.value_or(Metaballs::Kernel::kQuartic)),
        material(d.material));
  }

  // Object space to the scene: z along `axis` from `origin` (the identity for +z from the
  // origin), then the user's transform.
  static Transform placement(const Vec3& origin, const Vec3& axis,
                             const std::optional<TransformDesc>& user) {
    const Frame f = Frame::fromZ(normalize(axis));
    Matrix4 m = Matrix4::identity();
    for (int r = 0; r < 3; ++r) m.m[r] = {f.s[r], f.t[r], f.n[r], origin[r]};
    Matrix4 inv;
    m.inverse(&inv);
    const Transform t(m, inv);
    return user ? t.then(makeTransform(*user)) : t;
  }

  static float radians(std::optional<float> degrees) {
    return degrees ? *degrees * std::numbers::pi_v<float> / 180 : 2 * std::numbers::pi_v<float>;
  }

  void object(const CylinderDesc& d) {
    const Cylinder c{d.radius, 0, length(d.p1 - d.p0), radians(d.phiMax)};
    add(std::make_unique<Placed<Cylinder>>(c, placement(d.p0, d.p1 - d.p0, d.transform)),
        material(d.material));
  }

  void object(const DiskDesc& d) {
    const Disk disk{0, d.radius, d.innerRadius.value_or(0), radians(d.phiMax)};
    add(std::make_unique<Placed<Disk>>(disk, placement(d.center, d.normal, d.transform)),
        material(d.material));
  }

  void object(const BoxDesc& d) {
    add(std::make_unique<Placed<Box>>(Box{{d.min, d.max}},
                                      d.transform ? makeTransform(*d.transform) : Transform()),
        material(d.material));
  }

  void object(const MeshDesc& d) {
    MeshDefinition m = readMesh(d);
    if (scene_.settings.accelerator == AcceleratorKind::kLinear) {
      // The lecture's loop: every triangle an object of its own, tested by every ray.
      for (uint32_t t = 0; t < m.mesh->triangleCount(); ++t)
        if (!m.mesh->isDegenerate(t)) add(std::make_unique<Triangle>(m.mesh, t), m.faces[t]);
      return;
    }
    const PlacedMesh placed = placeMesh(std::move(m), placedTree());
    primitives_.push_back({placed.shape, placed.uniform, placed.parts});
  }

  void object(const InstanceDesc& d) {
    const PlacedMesh& m = meshes_.at(d.of);
    const Transform toWorld = d.transform ? makeTransform(*d.transform) : Transform();
    std::unique_ptr<Instance> shape;
    if (d.transformEnd) {
      shape = std::make_unique<Instance>(
          *m.shape, AnimatedTransform(toWorld, makeTransform(*d.transformEnd)));
      scene_.hasMotion = true;
    } else {
      shape = std::make_unique<Instance>(*m.shape, toWorld);
    }
    const Material* override = d.material ? material(*d.material) : nullptr;
    primitives_.push_back(
        {shape.get(), override ? override : m.uniform, override ? nullptr : m.parts});
    scene_.shapes.push_back(std::move(shape));
  }

  // A mesh read from its file, with a material per face: what an object or an instance places.
  struct MeshDefinition {
    std::shared_ptr<TriangleMesh> mesh;
    std::vector<const Material*> faces;
  };

  static MeshFile inlineMesh(const MeshDesc& d) {
    MeshFile m;
    m.mesh = std::make_shared<TriangleMesh>();
    const std::vector<float>& p = *d.positions;
    for (size_t i = 0; i < p.size(); i += 3)
      m.mesh->positions.push_back({p[i], p[i + 1], p[i + 2]});
    for (uint64_t k : *d.indices) m.mesh->indices.push_back(uint32_t(k));
    if (d.normals)
      for (size_t i = 0; i < d.normals->size(); i += 3)
        m.mesh->normals.push_back({(*d.normals)[i], (*d.normals)[i + 1], (*d.normals)[i + 2]});
    if (d.uvs)
      for (size_t i = 0; i < d.uvs->size(); i += 2)
        m.mesh->uvs.push_back({(*d.uvs)[i], (*d.uvs)[i + 1]});
    m.triangleMaterial.assign(m.mesh->triangleCount(), -1);
    return m;
  }

  MeshDefinition readMesh(const MeshDesc& d) {
    const Origin where = d.file ? d.at.child("file") : d.at;
    MeshFile obj;
    if (d.positions) {
      obj = inlineMesh(d);
    } else {
      const std::filesystem::path path = baseDir_ / *d.file;
      reserveMemoryFor(path, where);
      try {
        obj = readMeshFile(path, budget_ - std::min(budget_, scene_.geometryBytesEstimate));
      } catch (const InputError& e) {
        where.fail(e.what());
      }
    }
    scene_.inputFiles.insert(scene_.inputFiles.end(), obj.files.begin(), obj.files.end());
    if (d.transform) obj.mesh->apply(makeTransform(*d.transform));
    TriangleMesh& mesh = *obj.mesh;
    auto swapWinding = [&](size_t t) {
      std::swap(mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]);
    };
    if (d.reverseWinding.value_or(false))
      for (size_t t = 0; t < mesh.triangleCount(); ++t) swapWinding(t);
    if (d.faceNormals.value_or(false) && !mesh.normals.empty())
      for (size_t t = 0; t < mesh.triangleCount(); ++t) {
        const uint32_t* i = &mesh.indices[3 * t];
        const Vec3 w = cross(mesh.positions[i[1]] - mesh.positions[i[0]],
                             mesh.positions[i[2]] - mesh.positions[i[0]]);
        if (dot(w, mesh.normals[i[0]] + mesh.normals[i[1]] + mesh.normals[i[2]]) < 0)
          swapWinding(t);
      }
    const Material* override = d.material ? material(*d.material) : nullptr;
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
      warn(fmt::format("{}: {}: skipped {} degenerate triangle(s) of {}", where.file, where.path,
                       degenerate, obj.mesh->triangleCount()));
    for (auto& w : obj.warnings) warn(std::move(w));
    return {std::move(obj.mesh), std::move(faces)};
  }

  // A mesh shape with its BVH, with its face materials: `uniform` when all faces share one,
  // else `parts` (kept alive by the scene).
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

  PlacedMesh placeMesh(MeshDefinition&& d, MeshShape::Tree tree) {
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

  // A mesh in memory (vertices, indices, the reader's bookkeeping, its BVH) takes at most about
  // this many times its file's size; text OBJ far less.
  static constexpr uint64_t kMeshBytesPerFileByte = 8;

  void reserveMemoryFor(const std::filesystem::path& path, const Origin& where) {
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
  uint64_t budget_;
  std::map<std::string, const Material*> named_;
  std::map<std::string, PlacedMesh> meshes_;
  std::vector<Primitive> primitives_;
};

}  // namespace

Scene buildScene(const SceneDescription& description, const std::filesystem::path& baseDir,
                 std::vector<std::string>* warnings, const Limits& limits) {
  Scene scene;
  Builder(scene, baseDir, warnings, limits).build(description);
  return scene;
}

}  // namespace kousen
