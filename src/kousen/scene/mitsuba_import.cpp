#include "kousen/scene/mitsuba_import.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <pugixml.hpp>
#include <set>
#include <sstream>

#include "kousen/math/transform.h"
#include "kousen/scene/import_common.h"
#include "kousen/scene/spectrum.h"
#include "kousen/util/error.h"
#include "kousen/util/names.h"

namespace kousen {

namespace {

namespace fs = std::filesystem;
using Node = pugi::xml_node;

// Refractive indices Mitsuba knows by name (its table, at 589 nm).
constexpr std::pair<const char*, float> kNamedIors[] = {
    {"vacuum", 1.0f},      {"helium", 1.000036f},        {"hydrogen", 1.000132f},
    {"air", 1.000277f},    {"carbon dioxide", 1.00045f}, {"water", 1.333f},
    {"acetone", 1.36f},    {"ethanol", 1.361f},          {"carbon tetrachloride", 1.461f},
    {"glycerol", 1.4729f}, {"benzene", 1.501f},          {"silicone oil", 1.52045f},
    {"bromine", 1.661f},   {"water ice", 1.31f},         {"fused quartz", 1.458f},
    {"pyrex", 1.470f},     {"acrylic glass", 1.49f},     {"polypropylene", 1.49f},
    {"bk7", 1.5046f},      {"sodium chloride", 1.544f},  {"amber", 1.55f},
    {"pet", 1.5750f},      {"diamond", 2.419f}};

// One scene file: its text (for line numbers) and parsed document.
struct XmlFile {
  fs::path path;
  std::string text;
  pugi::xml_document doc;
  int line(const Node& n) const {
    const auto offset = size_t(std::max<ptrdiff_t>(0, n.offset_debug()));
    return 1 + int(std::count(text.begin(), text.begin() + std::min(offset, text.size()), '\n'));
  }
};

class Importer {
 public:
  Importer(fs::path root, std::vector<std::string>* warnings,
           const std::map<std::string, std::string>& parameters)
      : root_(std::move(root)), warnings_(warnings), defaults_(parameters) {}

  // Every parameter set from outside is one the scene declares.
  void checkParameters(const fs::path& file, const std::map<std::string, std::string>& parameters) {
    std::vector<std::string_view> names(declared_.begin(), declared_.end());
    for (const auto& [name, value] : parameters)
      if (!declared_.count(name))
        throw InputError(fmt::format("{}: -D {}: {}", file.string(), name,
                                     names.empty() ? "the scene has no $parameters"
                                                   : unknownNameMessage("parameter", name, names)));
  }

  void parseFile(const fs::path& path, int depth) {
    if (depth > 32)
      throw InputError(fmt::format("{}: includes nest deeper than 32 (a cycle?)", path.string()));
    checkReadableFile(path, "Mitsuba scene");
    sources_.push_back(path);
    std::ifstream in(path, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    parseText(buffer.str(), path, depth);
  }

  // `path` names the text in messages; includes and files resolve against its folder.
  void parseText(std::string text, const fs::path& path, int depth) {
    auto file = std::make_unique<XmlFile>();
    file->path = path;
    file->text = std::move(text);
    const pugi::xml_parse_result parsed =
        file->doc.load_buffer(file->text.data(), file->text.size());
    if (!parsed) {
      const size_t offset =
          std::min(size_t(std::max<ptrdiff_t>(0, parsed.offset)), file->text.size());
      const int line = 1 + int(std::count(file->text.begin(), file->text.begin() + offset, '\n'));
      throw InputError(
          fmt::format("{}:{}: XML error: {}", path.string(), line, parsed.description()));
    }
    const Node scene = file->doc.child("scene");
    if (!scene) throw InputError(fmt::format("{}: no <scene> element", path.string()));
    files_.push_back(std::move(file));
    const XmlFile& f = *files_.back();
    for (const Node& child : scene.children()) {
      if (child.type() != pugi::node_element) continue;
      element(child, f, depth);
    }
  }

  SceneDescription result(const fs::path& file) {
    for (const auto& [xml, node] : pendingShapes_) shape(*xml, node);
    pendingShapes_.clear();
    SceneDescription d;
    d.at = {file.string(), ""};
    if (!camera_) {
      camera_ = importedCamera(Transform(), {-1, 0, 0}, 1, 1);
      camera_->at = d.at.child("camera");
      camera_->screen->at = camera_->at.child("screen");
    }
    d.camera = *camera_;
    if (image_.at.file.empty()) image_.at = d.at.child("image");
    if (render_.at.file.empty()) render_.at = d.at.child("render");
    d.image = image_;
    d.render = render_;
    d.background = colourOf(background_);
    d.sources = std::move(sources_);
    d.objects = std::move(objects_);
    if (!lights_.empty()) d.lights = std::move(lights_);
    d.environment = std::move(environment_);
    return d;
  }

 private:
  Origin at(const XmlFile& f, const Node& n) const {
    return importedOrigin(f.path.string(), f.line(n), fmt::format("<{}>", n.name()));
  }
  static MaterialDesc greyDiffuse(const Origin& at) {
    MaterialDesc m;
    m.at = at;
    m.diffuse = Colour{Rgb{0.5f}, true};
    return m;
  }
  static RenderDesc pathTracer(const Origin& at, int maxDepth) {
    return {at, IntegratorKind::kPath, std::nullopt, maxDepth, std::nullopt, std::nullopt};
  }
  [[noreturn]] void fail(const XmlFile& f, const Node& n, const std::string& what) const {
    throw InputError(fmt::format("{}:{}: <{}>: {}", f.path.string(), f.line(n), n.name(), what));
  }
  void warn(const XmlFile& f, const Node& n, const std::string& what) {
    if (warnings_)
      warnings_->push_back(
          fmt::format("{}:{}: <{}>: {}", f.path.string(), f.line(n), n.name(), what));
  }

  // An attribute with $parameters replaced by their defaults.
  std::string attribute(const XmlFile& f, const Node& n, const char* name) const {
    std::string v = n.attribute(name).as_string();
    for (size_t at = v.find('$'); at != std::string::npos; at = v.find('$', at)) {
      size_t end = at + 1;
      while (end < v.size() && (std::isalnum(static_cast<unsigned char>(v[end])) || v[end] == '_'))
        ++end;
      const std::string key = v.substr(at + 1, end - at - 1);
      const auto it = defaults_.find(key);
      if (it == defaults_.end()) fail(f, n, fmt::format("no value for ${}", key));
      v.replace(at, end - at, it->second);
      at += it->second.size();
    }
    return v;
  }
  static std::vector<double> numbersIn(const std::string& s) {
    std::vector<double> v;
    std::string t = s;
    std::replace(t.begin(), t.end(), ',', ' ');
    std::istringstream in(t);
    for (double x; in >> x;) v.push_back(x);
    return v;
  }
  // The one finite number in attribute `name`.
  double number(const XmlFile& f, const Node& n, const char* name = "value") const {
    const auto v = numbersIn(attribute(f, n, name));
    if (v.size() != 1 || !std::isfinite(v[0]))
      fail(f, n, fmt::format("expected one number as '{}'", name));
    return v[0];
  }

  // The property child `name` of `n` (any tag), if any; marks it read.
  Node property(const Node& n, const std::string& name) {
    for (const Node& c : n.children())
      if (c.type() == pugi::node_element && name == c.attribute("name").as_string()) {
        read_.insert(c.internal_object());
        return c;
      }
    return {};
  }
  double numberProperty(const XmlFile& f, const Node& n, const std::string& name, double fallback) {
    const Node p = property(n, name);
    return p ? number(f, p) : fallback;
  }
  int integerProperty(const XmlFile& f, const Node& n, const std::string& name, int fallback,
                      int lo, int hi) {
    const Node p = property(n, name);
    if (!p) return fallback;
    const double v = number(f, p);
    if (!(v >= lo && v <= hi) || v != std::floor(v))
      fail(f, p, fmt::format("expected a whole number from {} to {}", lo, hi));
    return int(v);
  }
  std::string stringProperty(const XmlFile& f, const Node& n, const std::string& name,
                             const std::string& fallback) {
    const Node p = property(n, name);
    return p ? attribute(f, p, "value") : fallback;
  }
  bool boolProperty(const XmlFile& f, const Node& n, const std::string& name, bool fallback) {
    const Node p = property(n, name);
    return p ? attribute(f, p, "value") == "true" : fallback;
  }
  Vec3 pointProperty(const XmlFile& f, const Node& n, const std::string& name,
                     const Vec3& fallback) {
    const Node p = property(n, name);
    return p ? pointOf(f, p) : fallback;
  }
  Vec3 pointOf(const XmlFile& f, const Node& p) const {
    if (p.attribute("value")) {
      const auto v = numbersIn(attribute(f, p, "value"));
      if (v.size() == 1) return Vec3{float(v[0])};
      if (v.size() != 3) fail(f, p, "expected 3 numbers");
      return {float(v[0]), float(v[1]), float(v[2])};
    }
    auto axis = [&](const char* a) { return p.attribute(a) ? float(number(f, p, a)) : 0.0f; };
    return {axis("x"), axis("y"), axis("z")};
  }

  // rgb, spectrum (a value, λ:value pairs or a file), float; nothing for textures (looked up by
  // the caller).
  std::optional<Vec3> colour(const XmlFile& f, const Node& n, const std::string& name) {
    const Node p = property(n, name);
    if (!p) return std::nullopt;
    const std::string tag = p.name();
    const std::string value = p.attribute("filename") ? "" : attribute(f, p, "value");
    if (tag == "rgb") {
      const auto v = numbersIn(value);
      if (v.size() == 1) return Vec3{float(v[0])};
      if (v.size() != 3) fail(f, p, "expected 3 numbers");
      return Vec3{float(v[0]), float(v[1]), float(v[2])};
    }
    if (tag == "float") return Vec3{float(number(f, p))};
    if (tag == "spectrum") {
      if (p.attribute("filename")) return spectrumFile(f, p);
      if (value.find(':') == std::string::npos) {
        const auto v = numbersIn(value);
        if (v.size() != 1) fail(f, p, "expected a value or wavelength:value pairs");
        return Vec3{float(v[0])};
      }
      return sampledSpectrum(f, p, value);
    }
    if (tag == "texture" || tag == "ref") return std::nullopt;
    fail(f, p, "expected a colour");
  }
  // A sampled spectrum as linear sRGB, as Mitsuba's RGB variants take it (scene/spectrum.h):
  // bounded (a reflectance) unless it is an emitter's.
  Vec3 sampledSpectrum(const XmlFile& f, const Node& p, const std::string& value) {
    std::vector<std::pair<double, double>> samples;
    std::string t = value;
    std::replace(t.begin(), t.end(), ',', ' ');
    std::istringstream in(t);
    for (std::string pair; in >> pair;) {
      const size_t colon = pair.find(':');
      if (colon == std::string::npos) fail(f, p, fmt::format("'{}' is not wavelength:value", pair));
      char* end1 = nullptr;
      char* end2 = nullptr;
      const std::string l = pair.substr(0, colon), v = pair.substr(colon + 1);
      const double wavelength = std::strtod(l.c_str(), &end1),
                   value = std::strtod(v.c_str(), &end2);
      if (l.empty() || v.empty() || *end1 || *end2 || !std::isfinite(wavelength) ||
          !std::isfinite(value))
        fail(f, p, fmt::format("'{}' is not wavelength:value", pair));
      samples.emplace_back(wavelength, value);
    }
    return spectrumOf(f, p, std::move(samples));
  }
  // A spectrum file as Mitsuba reads one: a wavelength and a value a line, '#' comments.
  Vec3 spectrumFile(const XmlFile& f, const Node& p) {
    const fs::path path = resolve(f, p, attribute(f, p, "filename"));
    checkReadableFile(path, "spectrum");
    sources_.push_back(path);
    std::ifstream in(path);
    std::vector<std::pair<double, double>> samples;
    int number = 0;
    for (std::string line; std::getline(in, line);) {
      ++number;
      if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos)
        continue;
      const auto v = numbersIn(line);
      if (v.size() != 2 || !std::isfinite(v[0]) || !std::isfinite(v[1]))
        throw InputError(
            fmt::format("{}:{}: expected a wavelength and a value", path.string(), number));
      samples.emplace_back(v[0], v[1]);
    }
    return spectrumOf(f, p, std::move(samples));
  }
  Vec3 spectrumOf(const XmlFile& f, const Node& p, std::vector<std::pair<double, double>> samples) {
    if (samples.size() < 2) fail(f, p, "a sampled spectrum needs two wavelengths at least");
    for (size_t i = 1; i < samples.size(); ++i)
      if (!(samples[i].first > samples[i - 1].first))
        fail(f, p, "the wavelengths must rise from one sample to the next");
    bool emitter = false;
    for (Node a = p.parent(); a; a = a.parent()) emitter |= std::string(a.name()) == "emitter";
    return spectrumToLinearSrgb(samples, !emitter);
  }

  // A to_world-style <transform>: its steps applied in order.
  Transform transform(const XmlFile& f, const Node& t) {
    Transform m;
    for (const Node& step : t.children()) {
      if (step.type() != pugi::node_element) continue;
      const std::string kind = step.name();
      Transform s;
      if (kind == "translate") {
        s = Transform::translate(pointOf(f, step));
      } else if (kind == "scale") {
        auto factor = [&](const char* a) {
          return step.attribute(a) ? float(number(f, step, a)) : 1.0f;
        };
        const Vec3 v = step.attribute("value") ? pointOf(f, step)
                                               : Vec3{factor("x"), factor("y"), factor("z")};
        if (v.x == 0 || v.y == 0 || v.z == 0) fail(f, step, "scale by zero");
        s = Transform::scale(v);
      } else if (kind == "rotate") {
        const Vec3 axis = step.attribute("axis") ? [&] {
          const auto v = numbersIn(attribute(f, step, "axis"));
          if (v.size() != 3) fail(f, step, "expected an axis of 3 numbers");
          return Vec3{float(v[0]), float(v[1]), float(v[2])};
        }()
                                                 : pointOf(f, step);
        if (!(length(axis) > 0)) fail(f, step, "rotation about the zero vector");
        s = Transform::rotate(axis, float(number(f, step, "angle")));
      } else if (kind == "matrix") {
        const auto v = numbersIn(attribute(f, step, "value"));
        if (v.size() != 16 && v.size() != 9) fail(f, step, "expected 16 (or 9) numbers");
        Matrix4 mat = Matrix4::identity();
        const int n = v.size() == 16 ? 4 : 3;
        for (int r = 0; r < n; ++r)
          for (int c = 0; c < n; ++c) mat.m[r][c] = float(v[size_t(r * n + c)]);
        Matrix4 inv;
        if (!mat.inverse(&inv)) fail(f, step, "the matrix is singular");
        s = Transform(mat, inv);
      } else if (kind == "lookat") {
        s = lookAt(f, step);
      } else {
        fail(f, step, fmt::format("unknown transform step <{}>", kind));
      }
      m = m.then(s);
    }
    return m;
  }
  // Mitsuba's look_at: +z towards the target, +x = up × z (its "left"), +y the new up.
  Transform lookAt(const XmlFile& f, const Node& step) {
    auto vec = [&](const char* a) {
      const auto v = numbersIn(attribute(f, step, a));
      if (v.size() != 3) fail(f, step, fmt::format("'{}' needs 3 numbers", a));
      return Vec3{float(v[0]), float(v[1]), float(v[2])};
    };
    const Vec3 origin = vec("origin"), target = vec("target");
    const Vec3 up = step.attribute("up") ? vec("up") : Vec3{0, 1, 0};
    const Vec3 dir = normalize(target - origin);
    const Vec3 left = cross(up, dir);
    if (!(length(left) > 0)) fail(f, step, "the up vector is parallel to the view direction");
    const Vec3 x = normalize(left), y = cross(dir, x);
    Matrix4 m = Matrix4::identity();
    for (int r = 0; r < 3; ++r)
      m.m[r][0] = x[r], m.m[r][1] = y[r], m.m[r][2] = dir[r], m.m[r][3] = origin[r];
    Matrix4 inv;
    m.inverse(&inv);
    return {m, inv};
  }
  Transform toWorld(const XmlFile& f, const Node& n) {
    const Node t = property(n, "to_world");
    return t ? transform(f, t) : Transform();
  }

  fs::path resolve(const XmlFile& f, const Node& n, const std::string& name) {
    // Beside the file that names it, beside the main scene file (fragments name paths from
    // there), then along the <path> entries.
    std::error_code ec;
    for (const fs::path& dir : {f.path.parent_path(), root_})
      if (fs::is_regular_file(dir / name, ec)) return dir / name;
    for (const fs::path& dir : searchPaths_)
      if (fs::is_regular_file(dir / name, ec)) return dir / name;
    fail(f, n, fmt::format("cannot find the file '{}'", name));
  }
  std::string relative(const fs::path& path) const {
    return path.lexically_normal().lexically_relative(root_.lexically_normal()).generic_string();
  }

  void warnUnread(const XmlFile& f, const Node& n) {
    for (const Node& c : n.children())
      if (c.type() == pugi::node_element && c.attribute("name") &&
          !read_.count(c.internal_object()))
        warn(f, c, fmt::format("'{}' is not supported; ignored", c.attribute("name").as_string()));
  }

  void element(const Node& n, const XmlFile& f, int depth) {
    const std::string tag = n.name();
    if (tag == "default") {
      // The first default of a name holds (one set by -D comes before all).
      defaults_.emplace(n.attribute("name").as_string(), n.attribute("value").as_string());
      declared_.insert(n.attribute("name").as_string());
    } else if (tag == "include") {
      parseFile(resolve(f, n, attribute(f, n, "filename")), depth + 1);
    } else if (tag == "path") {
      searchPaths_.push_back(f.path.parent_path() / attribute(f, n, "value"));
    } else if (tag == "integrator") {
      integrator(f, n);
    } else if (tag == "sensor") {
      sensor(f, n);
    } else if (tag == "bsdf") {
      const std::string id = n.attribute("id").as_string();
      if (id.empty()) warn(f, n, "a top-level BSDF without an id is never used");
      bsdfs_[id] = bsdf(f, n);
    } else if (tag == "texture") {
      textures_[n.attribute("id").as_string()] = texture(f, n);
    } else if (tag == "emitter") {
      if (attribute(f, n, "type") == "area")
        areaEmitters_[n.attribute("id").as_string()] = areaRadiance(f, n);
      else
        emitter(f, n);
    } else if (tag == "shape") {
      // References may point forward, or into files included later: shapes wait until every
      // file is read.
      pendingShapes_.emplace_back(&f, n);
    } else {
      warn(f, n, "not supported; ignored");
    }
  }

  // What a stood-in integrator changes in the picture, when rendered by the path tracer.
  static std::string integratorStandIn(const std::string& type) {
    if (type == "volpath" || type == "volpathmis")
      return "participating media are ignored: no fog, smoke or light scattered inside objects";
    if (type == "ptracer") return "the same expected image, with its noise elsewhere";
    if (type == "prb" || type == "prb_basic" || type == "prb_projective" ||
        type == "direct_projective")
      return "the same expected image (Kousen does not differentiate)";
    if (type == "stokes") return "the intensity image only: polarization is not rendered";
    return "the image is a path-traced one, not that of this integrator";
  }

  void integrator(const XmlFile& f, const Node& n) {
    const std::string type = attribute(f, n, "type");
    if (type == "moment" || type == "aov") {
      // Both wrap the integrator whose image they write (the moment integrator's first moment,
      // the aov integrator's image channels); their extra channels are not rendered.
      property(n, "aovs");
      const Node inner = n.child("integrator");
      if (!inner) {
        warn(f, n,
             fmt::format("integrator '{}' without an inner one is stood in for by the path "
                         "tracer: the image is a path-traced one",
                         type));
        render_ = pathTracer(at(f, n), 100);
        return;
      }
      for (const Node& c : n.children())
        if (c != inner) read_.insert(c.internal_object());
      integrator(f, inner);
      return;
    }
    int depth = integerProperty(f, n, "max_depth", -1, -1, 1 << 30);
    if (type == "direct") {
      depth = 2;  // emitters seen directly and one bounce of their light
      property(n, "emitter_samples"), property(n, "bsdf_samples");
    } else if (type != "path") {
      warn(f, n,
           fmt::format("integrator '{}' is stood in for by the path tracer: {}", type,
                       integratorStandIn(type)));
    }
    // Mitsuba counts the camera ray as a bounce: its max_depth 2 is Kousen's 1 (direct light);
    // −1 (no limit) becomes Kousen's 100, with Russian roulette ending paths long before.
    render_ = pathTracer(at(f, n), depth < 0 ? 100 : std::max(0, depth - 1));
    property(n, "rr_depth"), property(n, "hide_emitters");
    warnUnread(f, n);
  }

  void sensor(const XmlFile& f, const Node& n) {
    const std::string type = attribute(f, n, "type");
    if (type != "perspective" && type != "thinlens")
      warn(f, n,
           fmt::format("sensor '{}' is stood in for by a perspective camera: the picture "
                       "has a perspective projection",
                       type));
    if (const Node film = n.child("film")) {
      width_ = integerProperty(f, film, "width", 768, 1, 1 << 30);
      height_ = integerProperty(f, film, "height", 576, 1, 1 << 30);
      image_.at = at(f, film);
      image_.width = width_, image_.height = height_;
      if (const Node filter = film.child("rfilter")) image_.filter = rfilter(f, filter);
      property(film, "pixel_format"), property(film, "file_format"),
          property(film, "component_format");
      warnUnread(f, film);
    }
    if (const Node sampler = n.child("sampler")) {
      image_.spp = integerProperty(f, sampler, "sample_count", 4, 1, 1 << 30);
      property(sampler, "seed");
      warnUnread(f, sampler);
    }
    // The field of view as Mitsuba's parse_fov has it: `fov` along `fov_axis`, or else that of
    // a focal length (`focal_length`, "50mm" by default) on 35 mm film, which spans the film's
    // 36 × 24 mm diagonal and so is taken along the image's diagonal.
    const Node fovNode = property(n, "fov"), focalNode = property(n, "focal_length");
    if (fovNode && focalNode) fail(f, n, "give either 'fov' or 'focal_length', not both");
    double degrees;
    std::string axis;
    if (fovNode) {
      degrees = number(f, fovNode);
      axis = stringProperty(f, n, "fov_axis", "x");
    } else {
      std::string length = focalNode ? attribute(f, focalNode, "value") : "50mm";
      if (length.size() > 2 && length.ends_with("mm")) length.resize(length.size() - 2);
      const auto value = numbersIn(length);
      if (value.size() != 1 || !(value[0] > 0) || !std::isfinite(value[0]))
        fail(f, focalNode ? focalNode : n, "the focal length must be a positive number of mm");
      degrees = 2 * std::atan(std::hypot(36.0, 24.0) / (2 * value[0])) * 180 / std::numbers::pi;
      axis = "diagonal";
      property(n, "fov_axis");
    }
    if (!(degrees > 0 && degrees < 180)) fail(f, n, "the field of view must be between 0 and 180");
    const double fov = degrees * std::numbers::pi / 180, t = std::tan(fov / 2);
    if (axis == "smaller") axis = width_ < height_ ? "x" : "y";
    if (axis == "larger") axis = width_ < height_ ? "y" : "x";
    const double aspect = double(width_) / height_;
    double right = t, top = t / aspect;
    if (axis == "y") top = t, right = t * aspect;
    if (axis == "diagonal") {
      const double d = std::hypot(double(width_), double(height_));
      right = t * width_ / d, top = t * height_ / d;
    } else if (axis != "x" && axis != "y") {
      fail(f, n,
           fmt::format("unknown fov_axis '{}'; available: x, y, diagonal, smaller, larger", axis));
    }
    // Mitsuba's image right is the camera's −x (look_at's +x is "left").
    camera_ = importedCamera(toWorld(f, n), {-1, 0, 0}, right, top);
    camera_->at = at(f, n);
    camera_->screen->at = camera_->at.child("screen");
    if (type == "thinlens") {
      camera_->aperture = float(numberProperty(f, n, "aperture_radius", 0));
      camera_->focusDistance = float(numberProperty(f, n, "focus_distance", 0));
    } else {
      property(n, "focus_distance");
    }
    property(n, "near_clip"), property(n, "far_clip");
    warnUnread(f, n);
  }

  FilterDesc rfilter(const XmlFile& f, const Node& n) {
    const std::string type = attribute(f, n, "type");
    using K = PixelFilter::Kind;
    if (type == "box") return {at(f, n), K::kBox, 0.5f, false};
    if (type == "tent")
      return {at(f, n), K::kTent, float(numberProperty(f, n, "radius", 1)), false};
    if (type == "gaussian") {
      property(n, "stddev");
      return {at(f, n), K::kGaussian, std::nullopt, true};
    }
    if (type != "mitchell")
      warn(f, n,
           fmt::format("filter '{}' is stood in for by 'gaussian': edges and fine detail "
                       "are as soft as a Gaussian filter makes them",
                       type));
    return {at(f, n), type == "mitchell" ? K::kMitchell : K::kGaussian, std::nullopt, true};
  }

  double ior(const XmlFile& f, const Node& n, const std::string& name, double fallback) {
    const Node p = property(n, name);
    if (!p) return fallback;
    if (std::string(p.name()) == "string") {
      const std::string v = attribute(f, p, "value");
      for (const auto& [known, value] : kNamedIors)
        if (v == known) return value;
      fail(f, p, fmt::format("unknown index of refraction '{}'", v));
    }
    return number(f, p);
  }
  // The microfacet width of a rough BSDF, and its distribution into `m` (Mitsuba's default is
  // Beckmann: docs/import.md).
  float alpha(const XmlFile& f, const Node& n, MaterialDesc& m) {
    // Mitsuba's names for the distributions are Kousen's.
    const std::string distribution = stringProperty(f, n, "distribution", "beckmann");
    const auto d = valueNamed<Distribution>(distribution);
    if (!d)
      fail(f, n,
           unknownNameMessage("microfacet distribution", distribution, namesOf<Distribution>()));
    if (*d == Distribution::kBeckmann) m.distribution = *d;
    const Node u = property(n, "alpha_u");
    double a = numberProperty(f, n, "alpha", 0.1);
    if (u) {
      const double au = number(f, u), av = numberProperty(f, n, "alpha_v", au);
      if (au != av)
        warn(f, n,
             "anisotropic roughness is stood in for by the mean alpha: highlights are round "
             "where they would be stretched");
      a = 0.5 * (au + av);
    }
    property(n, "sample_visible");
    return float(std::clamp(a, 0.0, 1.0));
  }
  // A colour property or a texture of one, as Kousen material keys `key` (or `texture`).
  void colourOrTexture(const XmlFile& f, const Node& n, const std::string& name, Vec3 fallback,
                       MaterialDesc& m) {
    const Node p = property(n, name);
    if (p && std::string(p.name()) == "texture") {
      m.texture = texture(f, p);
      return;
    }
    if (p && std::string(p.name()) == "ref") {
      const auto it = textures_.find(p.attribute("id").as_string());
      if (it == textures_.end())
        fail(f, p, fmt::format("no texture with id '{}'", p.attribute("id").as_string()));
      m.texture = it->second;
      return;
    }
    if (p) read_.erase(p.internal_object());  // colour() marks it again
    m.diffuse = colourOf(colour(f, n, name).value_or(fallback));
  }

  MaterialDesc bsdf(const XmlFile& f, const Node& n) {
    const std::string type = attribute(f, n, "type");
    MaterialDesc m;
    m.at = at(f, n);
    if (type == "twosided") {  // Kousen's surfaces are two-sided already
      const Node inner = n.child("bsdf");
      if (!inner) fail(f, n, "twosided needs a <bsdf> inside");
      return bsdf(f, inner);
    }
    if (type == "diffuse") {
      colourOrTexture(f, n, "reflectance", Vec3{0.5f}, m);
    } else if (type == "conductor" || type == "roughconductor") {
      m.diffuse = Colour{Rgb{0.0f}, true};
      const std::string material = stringProperty(f, n, "material", "none");
      const auto eta = colour(f, n, "eta"), k = colour(f, n, "k");
      if (eta || k) {
        m.eta = colourOf(eta.value_or(Vec3{0.0f})), m.k = colourOf(k.value_or(Vec3{1.0f}));
      } else if (material == "none") {
        m.reflect = Colour{Rgb{1.0f}, true};
      } else if (auto index = metalIndex(material)) {
        m.eta = colourOf(index->first), m.k = colourOf(index->second);
      } else {
        warn(f, n,
             fmt::format("conductor '{}' is not known; stood in for by gold: the metal has "
                         "gold's colour",
                         material));
        const auto gold = *metalIndex("Au");
        m.eta = colourOf(gold.first), m.k = colourOf(gold.second);
      }
      if (type == "roughconductor") m.roughness = alpha(f, n, m);
      property(n, "specular_reflectance");
    } else if (type == "dielectric" || type == "roughdielectric" || type == "thindielectric") {
      const double ratio = ior(f, n, "int_ior", 1.5046) / ior(f, n, "ext_ior", 1.000277);
      m.diffuse = Colour{Rgb{0.0f}, true};
      m.transmit = Colour{Rgb{1.0f}, true};
      m.ior = float(type == "thindielectric" ? 1.0 : ratio);
      if (type == "thindielectric")
        warn(f, n,
             "thindielectric is stood in for by a see-through dielectric of index 1: the pane "
             "shows no reflections");
      if (type == "roughdielectric") m.roughness = alpha(f, n, m);
      property(n, "specular_reflectance"), property(n, "specular_transmittance");
    } else if (type == "plastic" || type == "roughplastic") {
      colourOrTexture(f, n, "diffuse_reflectance", Vec3{0.5f}, m);
      const double ratio = ior(f, n, "int_ior", 1.49) / ior(f, n, "ext_ior", 1.000277);
      m.coat = CoatDesc{m.at.child("coat"), float(std::max(1.0, ratio)),
                        type == "roughplastic" ? alpha(f, n, m) : 0.0f};
      property(n, "nonlinear"), property(n, "specular_reflectance");
    } else {
      warn(f, n,
           fmt::format("BSDF '{}' is stood in for by grey diffuse 0.5: the surface loses "
                       "its colour, gloss and transparency",
                       type));
      return greyDiffuse(m.at);
    }
    warnUnread(f, n);
    return m;
  }

  TextureDesc texture(const XmlFile& f, const Node& n) {
    const std::string type = attribute(f, n, "type");
    if (type == "bitmap") {
      const fs::path path = resolve(f, n, stringProperty(f, n, "filename", ""));
      property(n, "filter_type"), property(n, "wrap_mode"), property(n, "raw");
      warnUnread(f, n);
      return ImageTextureDesc{at(f, n), relative(path)};
    }
    if (type == "checkerboard") {
      const Vec3 a = colour(f, n, "color0").value_or(Vec3{0.4f}),
                 b = colour(f, n, "color1").value_or(Vec3{0.2f});
      double scale = 1;
      if (const Node t = property(n, "to_uv")) {
        const Transform uv = transform(f, t);
        scale = length(uv.vector({1, 0, 0}));
      }
      warnUnread(f, n);
      // Mitsuba's checkerboard alternates every half unit of uv (color0 at the origin).
      return CheckerDesc{at(f, n), float(2 * scale), std::vector{colourOf(a), colourOf(b)}};
    }
    warn(f, n,
         fmt::format("texture '{}' is stood in for by a checkerboard: the surface shows "
                     "a grey checker pattern instead",
                     type));
    return CheckerDesc{at(f, n), std::nullopt, std::nullopt};
  }

  Vec3 areaRadiance(const XmlFile& f, const Node& n) {
    const Vec3 l = colour(f, n, "radiance").value_or(Vec3{1.0f});
    warnUnread(f, n);
    return l;
  }

  void emitter(const XmlFile& f, const Node& n) {
    const std::string type = attribute(f, n, "type");
    const Transform m = toWorld(f, n);
    const Colour inverseSquare = colourOf({0, 0, 1});
    if (type == "point") {
      Vec3 p = m.point({0, 0, 0});
      if (const Node q = property(n, "position")) p = pointOf(f, q);
      lights_.push_back(PointLightDesc{
          at(f, n), p, colourOf(colour(f, n, "intensity").value_or(Vec3{1.0f})), inverseSquare});
    } else if (type == "spot") {
      const double cutoff = numberProperty(f, n, "cutoff_angle", 20);
      lights_.push_back(SpotLightDesc{
          at(f, n), m.point({0, 0, 0}), m.vector({0, 0, 1}),
          colourOf(colour(f, n, "intensity").value_or(Vec3{1.0f})), inverseSquare, float(cutoff),
          float(std::min(cutoff, numberProperty(f, n, "beam_width", cutoff * 0.75)))});
    } else if (type == "directional") {
      Vec3 d = m.vector({0, 0, 1});
      if (const Node q = property(n, "direction")) d = pointOf(f, q);
      lights_.push_back(DirectionalLightDesc{
          at(f, n), d, colourOf(colour(f, n, "irradiance").value_or(Vec3{1.0f}))});
    } else if (type == "constant") {
      background_ = colour(f, n, "radiance").value_or(Vec3{1.0f});
    } else if (type == "envmap") {
      // Mitsuba's latitude-longitude map looks along −z at its left edge, Kousen's at its
      // centre column: half a turn about y between them.
      const fs::path path = resolve(f, n, stringProperty(f, n, "filename", ""));
      environment_ = EnvironmentDesc{
          at(f, n), relative(path), float(numberProperty(f, n, "scale", 1)), std::nullopt,
          transformSteps(Transform::rotate({0, 1, 0}, 180).then(m), at(f, n))};
    } else {
      warn(f, n,
           fmt::format("emitter '{}' is not supported; left out: its light is missing", type));
      return;
    }
    warnUnread(f, n);
  }

  void shape(const XmlFile& f, const Node& n) {
    const std::string type = attribute(f, n, "type");
    const Origin where = at(f, n);
    MaterialDesc material = greyDiffuse(where.child("material"));
    std::optional<Vec3> radiance;
    for (const Node& c : n.children()) {
      const std::string tag = c.name();
      if (tag == "bsdf" || tag == "emitter" || tag == "ref") read_.insert(c.internal_object());
      if (tag == "bsdf") {
        material = bsdf(f, c);
      } else if (tag == "emitter") {
        if (attribute(f, c, "type") != "area") fail(f, c, "a shape can only hold an area emitter");
        radiance = areaRadiance(f, c);
      } else if (tag == "ref") {
        const std::string id = c.attribute("id").as_string();
        if (auto b = bsdfs_.find(id); b != bsdfs_.end())
          material = b->second;
        else if (auto e = areaEmitters_.find(id); e != areaEmitters_.end())
          radiance = e->second;
        else
          fail(f, c, fmt::format("no BSDF or area emitter with id '{}'", id));
      }
    }
    const Transform m = toWorld(f, n);
    const bool flip = boolProperty(f, n, "flip_normals", false);
    if (radiance) {
      material.emission = colourOf(*radiance);
      material.emissionSides = Material::Sides::kFront;
    }
    // Analytic shapes emit outwards, or inwards when flipped; meshes by their winding, reversed.
    MaterialDesc analytic = material;
    if (radiance && flip) analytic.emissionSides = Material::Sides::kBack;
    const MaterialRef shapeMaterial{where.child("material"), analytic};
    const auto transform = m.isIdentity() ? std::nullopt : std::optional(transformSteps(m, where));
    MeshDesc mesh;
    mesh.at = where;
    if (type == "obj" || type == "ply") {
      mesh.file = relative(resolve(f, n, stringProperty(f, n, "filename", "")));
      if (boolProperty(f, n, "face_normals", false))
        warn(f, n, "face_normals: the file's vertex normals are kept");
    } else if (type == "rectangle") {
      mesh.positions = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
      mesh.indices = {0, 1, 2, 0, 2, 3};
      mesh.uvs = {0, 0, 1, 0, 1, 1, 0, 1};
    } else if (type == "disk") {  // the unit disc facing +z
      objects_.push_back(DiskDesc{
          where, {0, 0, 0}, {0, 0, 1}, 1, std::nullopt, std::nullopt, shapeMaterial, transform});
    } else if (type == "cube") {  // [−1, 1]³
      objects_.push_back(BoxDesc{where, Vec3{-1}, Vec3{1}, shapeMaterial, transform});
    } else if (type == "cylinder") {
      objects_.push_back(CylinderDesc{
          where, pointProperty(f, n, "p0", {0, 0, 0}), pointProperty(f, n, "p1", {0, 0, 1}),
          float(numberProperty(f, n, "radius", 1)), std::nullopt, shapeMaterial, transform});
    } else if (type == "sphere") {
      Vec3 c{0.0f};
      if (const Node q = property(n, "center")) c = pointOf(f, q);
      const double r = numberProperty(f, n, "radius", 1);
      const float s = length(m.vector({1, 0, 0}));
      objects_.push_back(SphereDesc{where, m.point(c), std::nullopt, float(r * s), shapeMaterial});
    } else {
      warn(f, n,
           fmt::format("shape '{}' is not supported; left out: it is missing from the "
                       "picture",
                       type));
      return;
    }
    if (mesh.file || mesh.positions) {
      mesh.transform = transform;
      mesh.faceNormals = true;
      if (flip) mesh.reverseWinding = true;
      mesh.material = MaterialRef{where.child("material"), material};
      objects_.push_back(std::move(mesh));
    }
    warnUnread(f, n);
  }

  fs::path root_;
  std::vector<std::string>* warnings_;
  std::vector<std::unique_ptr<XmlFile>> files_;
  std::map<std::string, std::string> defaults_;
  std::set<std::string> declared_;  // the names of <default> elements
  std::map<std::string, MaterialDesc> bsdfs_;
  std::map<std::string, TextureDesc> textures_;
  std::map<std::string, Vec3> areaEmitters_;
  std::vector<std::pair<const XmlFile*, Node>> pendingShapes_;
  std::vector<fs::path> searchPaths_;
  std::set<const void*> read_;  // property elements some reader looked at

  int width_ = 768, height_ = 576;
  std::optional<CameraDesc> camera_;
  ImageDesc image_{{}, 768, 576, 4, std::nullopt};
  RenderDesc render_ = pathTracer({}, 100);
  std::vector<ObjectDesc> objects_;
  std::vector<LightDesc> lights_;
  std::optional<EnvironmentDesc> environment_;
  Vec3 background_{0.0f};
  std::vector<fs::path> sources_;
};

}  // namespace

SceneDescription importMitsuba(const fs::path& file, std::vector<std::string>* warnings,
                               const std::map<std::string, std::string>& parameters) {
  Importer importer(file.parent_path(), warnings, parameters);
  importer.parseFile(file, 0);
  importer.checkParameters(file, parameters);
  return importer.result(file);
}

SceneDescription importMitsubaText(const std::string& text, const fs::path& name,
                                   std::vector<std::string>* warnings) {
  Importer importer(name.parent_path(), warnings, {});
  importer.parseText(text, name, 0);
  return importer.result(name);
}

}  // namespace kousen
