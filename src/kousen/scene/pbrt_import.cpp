#include "kousen/scene/pbrt_import.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>

#include "kousen/math/transform.h"
#include "kousen/scene/import_common.h"
#include "kousen/util/error.h"

namespace kousen {

namespace {

namespace fs = std::filesystem;

// ---- Tokens: words (directives, numbers, booleans), "strings", [ and ]; # comments.

struct Token {
  enum class Kind { kWord, kString, kOpen, kClose } kind;
  std::string text;
  int line;
};

std::vector<Token> tokenize(const std::string& text, const std::string& file) {
  std::vector<Token> tokens;
  int line = 1;
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (c == '\n') {
      ++line, ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == '[' || c == ']') {
      tokens.push_back(
          {c == '[' ? Token::Kind::kOpen : Token::Kind::kClose, std::string(1, c), line});
      ++i;
    } else if (c == '"') {
      const size_t end = text.find('"', i + 1);
      if (end == std::string::npos || text.find('\n', i + 1) < end)
        throw InputError(fmt::format("{}:{}: a string is not closed on its line", file, line));
      tokens.push_back({Token::Kind::kString, text.substr(i + 1, end - i - 1), line});
      i = end + 1;
    } else {
      size_t end = i;
      while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end])) &&
             text[end] != '[' && text[end] != ']' && text[end] != '"' && text[end] != '#')
        ++end;
      tokens.push_back({Token::Kind::kWord, text.substr(i, end - i), line});
      i = end;
    }
  }
  return tokens;
}

// ---- Parameter lists: "type name" value, or "type name" [ values ].

struct Param {
  std::string type, name;
  std::vector<double> numbers;
  std::vector<std::string> strings;
  std::vector<bool> bools;
  int line = 0;
  mutable bool used = false;
};

// The glasses' named spectra by their index at the d line; metals come from metalIndex.
struct NamedIndex {
  const char* name;
  float ior;
};
constexpr NamedIndex kGlasses[] = {{"glass-BK7", 1.5168f},   {"glass-BAF10", 1.6700f},
                                   {"glass-FK51A", 1.4866f}, {"glass-LASF9", 1.8503f},
                                   {"glass-F5", 1.6034f},    {"glass-F10", 1.6200f},
                                   {"glass-F11", 1.6209f}};

// "metal-Au-eta" and the like.
std::optional<Vec3> namedSpectrum(const std::string& name) {
  for (const NamedIndex& g : kGlasses)
    if (name == g.name) return Vec3{g.ior};
  for (const char* part : {"-eta", "-k"}) {
    const std::string suffix = part;
    if (name.starts_with("metal-") && name.ends_with(suffix))
      if (auto m = metalIndex(name.substr(6, name.size() - 6 - suffix.size())))
        return suffix == "-eta" ? m->first : m->second;
  }
  return std::nullopt;
}

class Params {
 public:
  Params(std::vector<Param> params, std::string directive, std::string file,
         std::vector<std::string>* warnings)
      : params_(std::move(params)),
        directive_(std::move(directive)),
        file_(std::move(file)),
        warnings_(warnings) {}

  const Param* find(const std::string& name) const {
    for (const Param& p : params_)
      if (p.name == name) {
        p.used = true;
        return &p;
      }
    return nullptr;
  }
  double number(const std::string& name, double fallback) const {
    const Param* p = find(name);
    if (!p) return fallback;
    if (p->numbers.empty()) fail(*p, "expected a number");
    return p->numbers[0];
  }
  // A whole number in [lo, hi].
  int integer(const std::string& name, int fallback, int lo, int hi) const {
    const Param* p = find(name);
    if (!p) return fallback;
    if (p->numbers.empty()) fail(*p, "expected a number");
    const double v = p->numbers[0];
    if (!(v >= lo && v <= hi) || v != std::floor(v))
      fail(*p, fmt::format("expected a whole number from {} to {}", lo, hi));
    return int(v);
  }
  bool boolean(const std::string& name, bool fallback) const {
    const Param* p = find(name);
    if (!p) return fallback;
    if (!p->bools.empty()) return p->bools[0];
    if (!p->strings.empty()) return p->strings[0] == "true";
    fail(*p, "expected true or false");
  }
  std::string string(const std::string& name, const std::string& fallback) const {
    const Param* p = find(name);
    if (!p) return fallback;
    if (p->strings.empty()) fail(*p, "expected a string");
    return p->strings[0];
  }
  std::vector<double> numbers(const std::string& name) const {
    const Param* p = find(name);
    return p ? p->numbers : std::vector<double>{};
  }
  // An RGB from "rgb"/"color", a single "float", a named or sampled "spectrum" or a
  // "blackbody" temperature; textures are looked up by the caller.
  std::optional<Vec3> colour(const std::string& name) const {
    const Param* p = find(name);
    if (!p || p->type == "texture") return std::nullopt;
    if (p->type == "rgb" || p->type == "color") {
      if (p->numbers.size() != 3) fail(*p, "expected 3 numbers");
      return Vec3{float(p->numbers[0]), float(p->numbers[1]), float(p->numbers[2])};
    }
    if (p->type == "float") {
      if (p->numbers.empty()) fail(*p, "expected a number");
      return Vec3{float(p->numbers[0])};
    }
    if (p->type == "spectrum") {
      if (!p->strings.empty()) {
        if (auto rgb = namedSpectrum(p->strings[0])) return rgb;
        warn(*p,
             fmt::format("the named spectrum '{}' is not known; stood in for by 1", p->strings[0]));
        return Vec3{1.0f};
      }
      // (wavelength, value) pairs: the mean value stands in, grey.
      if (p->numbers.size() < 2 || p->numbers.size() % 2) fail(*p, "expected (λ, value) pairs");
      double sum = 0;
      for (size_t i = 1; i < p->numbers.size(); i += 2) sum += p->numbers[i];
      warn(*p, "a sampled spectrum is stood in for by its mean, grey");
      return Vec3{float(sum / double(p->numbers.size() / 2))};
    }
    if (p->type == "blackbody") {
      warn(*p, "a blackbody emitter is stood in for by white of the same scale");
      return Vec3{1.0f};
    }
    fail(*p, fmt::format("expected a colour, found type '{}'", p->type));
  }
  std::optional<std::string> texture(const std::string& name) const {
    const Param* p = find(name);
    if (!p || p->type != "texture") return std::nullopt;
    if (p->strings.empty()) fail(*p, "expected a texture name");
    return p->strings[0];
  }
  // One warning per parameter no reader looked at.
  void warnUnused() const {
    for (const Param& p : params_)
      if (!p.used) warn(p, fmt::format("parameter '{}' is not supported; ignored", p.name));
  }
  [[noreturn]] void fail(const Param& p, const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {} '{}': {}", file_, p.line, directive_, p.name, what));
  }
  void warn(const Param& p, const std::string& what) const {
    if (warnings_)
      warnings_->push_back(fmt::format("{}:{}: {}: {}", file_, p.line, directive_, what));
  }

 private:
  std::vector<Param> params_;
  std::string directive_, file_;
  std::vector<std::string>* warnings_;
};

Transform fromColumnMajor(const std::vector<double>& v) {
  Matrix4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.m[r][c] = float(v[size_t(c) * 4 + r]);
  Matrix4 inv;
  if (!m.inverse(&inv)) throw std::invalid_argument("singular");
  return {m, inv};
}

float roughnessToAlpha(const Params& ps, const char* type) {
  double u = ps.number("roughness", -1), v = u;
  if (u < 0) {
    u = ps.number("uroughness", 0), v = ps.number("vroughness", 0);
    if (u != v && ps.find("uroughness"))
      ps.warn(*ps.find("uroughness"),
              fmt::format("anisotropic roughness of {} is stood in for by the mean", type));
  }
  const double r = 0.5 * (u + v);
  // pbrt-v4 maps "roughness" to the microfacet α by a square root unless told not to.
  return float(ps.boolean("remaproughness", true) ? std::sqrt(std::max(0.0, r)) : r);
}

// ---- The importer: pbrt's graphics state, written out as a Kousen scene description.

class Importer {
 public:
  Importer(fs::path root, std::vector<std::string>* warnings)
      : root_(std::move(root)), warnings_(warnings) {}

  void parseFile(const fs::path& file, int depth) {
    if (depth > 32)
      throw InputError(fmt::format("{}: includes nest deeper than 32 (a cycle?)", file.string()));
    checkReadableFile(file, "pbrt scene");
    sources_.push_back(file);
    std::ifstream in(file, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    parseText(buffer.str(), file, depth);
  }

  // `file` names the text in messages; includes resolve against its folder.
  void parseText(const std::string& text, const fs::path& file, int depth) {
    const std::vector<Token> tokens = tokenize(text, file.string());
    size_t i = 0;
    while (i < tokens.size()) directive(tokens, i, file, depth);
  }

  SceneDescription result(const fs::path& file) {
    SceneDescription d;
    d.at = {file.string(), ""};
    if (image_.at.file.empty()) image_.at = d.at.child("image");
    if (render_.at.file.empty()) render_.at = d.at.child("render");
    if (!camera_)
      camera_ = cameraDesc(Transform(), Params({}, "Camera", "", nullptr), d.at.child("camera"));
    d.camera = *camera_;
    d.image = image_;
    d.render = render_;
    d.background = colourOf(background_);
    d.sources = std::move(sources_);
    d.objects = std::move(objects_);
    if (!meshes_.empty()) d.meshes = std::move(meshes_);
    if (!lights_.empty()) d.lights = std::move(lights_);
    d.environment = std::move(environment_);
    return d;
  }

 private:
  struct AreaLight {
    Colour radiance;
    bool twoSided = false;
  };
  struct State {
    Transform ctm;
    bool reverse = false;
    MaterialDesc material = greyDiffuse();
    std::optional<AreaLight> areaLight;
  };
  static MaterialDesc greyDiffuse() {
    MaterialDesc m;
    m.diffuse = Colour{Rgb{0.5f}, true};
    return m;
  }
  // A texture as a material sees it: a constant colour, or one that varies.
  struct TextureValue {
    std::optional<Colour> constant;
    std::optional<TextureDesc> texture;
  };

  [[noreturn]] void fail(const fs::path& file, int line, const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", file.string(), line, what));
  }
  void warn(const fs::path& file, int line, const std::string& what) {
    if (warnings_) warnings_->push_back(fmt::format("{}:{}: {}", file.string(), line, what));
  }

  static std::string needString(const std::vector<Token>& t, size_t& i, const fs::path& file,
                                const std::string& directive) {
    if (i >= t.size() || t[i].kind != Token::Kind::kString)
      throw InputError(fmt::format("{}:{}: {} expects a quoted name", file.string(),
                                   i < t.size() ? t[i].line : t.back().line, directive));
    return t[i++].text;
  }
  static std::vector<double> needNumbers(const std::vector<Token>& t, size_t& i, size_t count,
                                         const fs::path& file, const std::string& directive) {
    const bool bracketed = i < t.size() && t[i].kind == Token::Kind::kOpen;
    if (bracketed) ++i;
    std::vector<double> v;
    for (; v.size() < count; ++i) {
      if (i >= t.size() || t[i].kind != Token::Kind::kWord)
        throw InputError(fmt::format("{}:{}: {} expects {} numbers", file.string(),
                                     i < t.size() ? t[i].line : t.back().line, directive, count));
      v.push_back(parseNumber(t[i], file));
    }
    if (bracketed) {
      if (i >= t.size() || t[i].kind != Token::Kind::kClose)
        throw InputError(fmt::format("{}:{}: {} expects ']' after {} numbers", file.string(),
                                     t[i - 1].line, directive, count));
      ++i;
    }
    return v;
  }
  static double parseNumber(const Token& t, const fs::path& file) {
    char* end = nullptr;
    const double v = std::strtod(t.text.c_str(), &end);
    if (t.text.empty() || *end != 0 || !std::isfinite(v))
      throw InputError(fmt::format("{}:{}: '{}' is not a number", file.string(), t.line, t.text));
    return v;
  }

  Params readParams(const std::vector<Token>& t, size_t& i, const fs::path& file,
                    const std::string& directive) {
    std::vector<Param> params;
    while (i < t.size() && t[i].kind == Token::Kind::kString) {
      Param p;
      p.line = t[i].line;
      std::istringstream decl(t[i].text);
      decl >> p.type >> p.name;
      if (p.name.empty())
        fail(file, p.line,
             fmt::format("{}: expected a parameter \"type name\", found \"{}\"", directive,
                         t[i].text));
      if (p.type == "point") p.type = "point3";
      if (p.type == "normal") p.type = "normal3";
      if (p.type == "vector") p.type = "vector3";
      ++i;
      auto value = [&](const Token& v) {
        if (v.kind == Token::Kind::kString)
          p.strings.push_back(v.text);
        else if (v.text == "true" || v.text == "false")
          p.bools.push_back(v.text == "true");
        else
          p.numbers.push_back(parseNumber(v, file));
      };
      if (i < t.size() && t[i].kind == Token::Kind::kOpen) {
        for (++i; i < t.size() && t[i].kind != Token::Kind::kClose; ++i) {
          if (t[i].kind == Token::Kind::kOpen) fail(file, t[i].line, "nested '['");
          value(t[i]);
        }
        if (i >= t.size()) fail(file, p.line, fmt::format("'{}': the list is not closed", p.name));
        ++i;
      } else if (i < t.size() && t[i].kind != Token::Kind::kClose) {
        value(t[i++]);
      } else {
        fail(file, p.line, fmt::format("'{}' has no value", p.name));
      }
      if (p.type == "bool" && !p.strings.empty())
        for (const std::string& s : p.strings) p.bools.push_back(s == "true");
      params.push_back(std::move(p));
    }
    return Params(std::move(params), directive, file.string(), warnings_);
  }

  void directive(const std::vector<Token>& t, size_t& i, const fs::path& file, int depth) {
    const Token& d = t[i++];
    if (d.kind != Token::Kind::kWord)
      fail(file, d.line, fmt::format("expected a directive, found '{}'", d.text));
    const std::string& name = d.text;
    if (!transformDirective(name, t, i, file, d) && !blockDirective(name, t, i, file, d, depth) &&
        !optionDirective(name, t, i, file, d) && !worldDirective(name, t, i, file, d))
      fail(file, d.line, fmt::format("unknown directive '{}'", name));
  }

  // The current transform: Translate … ReverseOrientation, and the motion directives (ignored).
  bool transformDirective(const std::string& name, const std::vector<Token>& t, size_t& i,
                          const fs::path& file, const Token& d) {
    State& s = states_.back();
    auto concat = [&](const Transform& m) { s.ctm = m.then(s.ctm); };
    if (name == "Translate") {
      const auto v = needNumbers(t, i, 3, file, name);
      concat(Transform::translate({float(v[0]), float(v[1]), float(v[2])}));
    } else if (name == "Scale") {
      const auto v = needNumbers(t, i, 3, file, name);
      if (v[0] == 0 || v[1] == 0 || v[2] == 0) fail(file, d.line, "Scale by zero");
      concat(Transform::scale({float(v[0]), float(v[1]), float(v[2])}));
    } else if (name == "Rotate") {
      const auto v = needNumbers(t, i, 4, file, name);
      const Vec3 axis{float(v[1]), float(v[2]), float(v[3])};
      if (!(length(axis) > 0)) fail(file, d.line, "Rotate about the zero vector");
      concat(Transform::rotate(axis, float(v[0])));
    } else if (name == "LookAt") {
      const auto v = needNumbers(t, i, 9, file, name);
      concat(lookAt({float(v[0]), float(v[1]), float(v[2])},
                    {float(v[3]), float(v[4]), float(v[5])},
                    {float(v[6]), float(v[7]), float(v[8])}, file, d.line));
    } else if (name == "Transform" || name == "ConcatTransform") {
      const auto v = needNumbers(t, i, 16, file, name);
      Transform m;
      try {
        m = fromColumnMajor(v);
      } catch (const std::invalid_argument&) {
        fail(file, d.line, fmt::format("{}: the matrix is singular", name));
      }
      if (name == "Transform")
        s.ctm = m;
      else
        concat(m);
    } else if (name == "Identity") {
      s.ctm = Transform();
    } else if (name == "CoordinateSystem") {
      namedFrames_[needString(t, i, file, name)] = s.ctm;
    } else if (name == "CoordSysTransform") {
      const std::string frame = needString(t, i, file, name);
      if (frame == "camera")
        s.ctm = cameraFromWorld_.inverse();
      else if (auto it = namedFrames_.find(frame); it != namedFrames_.end())
        s.ctm = it->second;
      else
        fail(file, d.line, fmt::format("no coordinate system named '{}'", frame));
    } else if (name == "ReverseOrientation") {
      s.reverse = !s.reverse;
    } else if (name == "ActiveTransform" || name == "TransformTimes") {
      if (name == "ActiveTransform")
        ++i;
      else
        needNumbers(t, i, 2, file, name);
      warn(file, d.line, fmt::format("{} (motion blur) is not supported; ignored", name));
    } else {
      return false;
    }
    return true;
  }

  // Blocks and files: attributes, the world, objects and their instances, includes.
  bool blockDirective(const std::string& name, const std::vector<Token>& t, size_t& i,
                      const fs::path& file, const Token& d, int depth) {
    State& s = states_.back();
    if (name == "AttributeBegin" || name == "TransformBegin") {
      states_.push_back(s);
      transformOnly_.push_back(name == "TransformBegin");
    } else if (name == "AttributeEnd" || name == "TransformEnd") {
      if (states_.size() <= 1) fail(file, d.line, fmt::format("{} without a Begin", name));
      const State inner = states_.back();
      states_.pop_back();
      if (transformOnly_.back()) {  // TransformEnd restores only the transform
        const Transform ctm = states_.back().ctm;
        states_.back() = inner;
        states_.back().ctm = ctm;
      }
      transformOnly_.pop_back();
    } else if (name == "WorldBegin") {
      namedFrames_["world"] = Transform();
      s.ctm = Transform();
    } else if (name == "WorldEnd") {
    } else if (name == "ObjectBegin") {
      const std::string object = needString(t, i, file, name);
      if (currentObject_) fail(file, d.line, "ObjectBegin inside another object");
      states_.push_back(s);
      transformOnly_.push_back(false);
      objectParts_[object];  // defined, even if empty
      currentObject_ = object;
    } else if (name == "ObjectEnd") {
      if (!currentObject_) fail(file, d.line, "ObjectEnd without ObjectBegin");
      currentObject_.reset();
      states_.pop_back();
      transformOnly_.pop_back();
    } else if (name == "ObjectInstance") {
      const std::string object = needString(t, i, file, name);
      const auto it = objectParts_.find(object);
      if (it == objectParts_.end())
        fail(file, d.line, fmt::format("no object named \"{}\"", object));
      for (const ObjectDesc& part : it->second) {
        const Origin at = importedOrigin(file.string(), d.line, "ObjectInstance");
        ObjectDesc placed = part;
        const bool moved = std::visit(
            [&](auto& p) {
              if constexpr (requires { p.transform; }) {
                // A mesh's instance gets the instance's transform; a disk or cylinder, its own
                // followed by the instance's.
                TransformDesc steps = p.transform.value_or(TransformDesc{});
                for (TransformStep& step : transformSteps(s.ctm, at)) steps.push_back(step);
                p.transform = std::move(steps);
                return true;
              } else {
                return false;
              }
            },
            placed);
        if (!moved)
          warn(file, d.line, "an instanced sphere is placed without the instance's transform");
        objects_.push_back(std::move(placed));
      }
    } else if (name == "Include" || name == "Import") {
      const fs::path included = file.parent_path() / needString(t, i, file, name);
      parseFile(included, depth + 1);
    } else {
      return false;
    }
    return true;
  }

  // The render's settings: camera, film, sampler, filter, integrator, and what is ignored.
  bool optionDirective(const std::string& name, const std::vector<Token>& t, size_t& i,
                       const fs::path& file, const Token& d) {
    State& s = states_.back();
    if (name == "Camera") {
      const std::string type = needString(t, i, file, name);
      Params ps = readParams(t, i, file, name);
      if (type != "perspective")
        warn(file, d.line,
             fmt::format("Camera \"{}\" is stood in for by a perspective camera", type));
      cameraFromWorld_ = s.ctm;
      namedFrames_["camera"] = s.ctm.inverse();
      cameraParams_ = std::make_shared<Params>(ps);  // the film may come later and change it
      camera_ = cameraDesc(s.ctm, ps, importedOrigin(file.string(), d.line, "Camera"));
      ps.warnUnused();
    } else if (name == "Film") {
      needString(t, i, file, name);
      Params ps = readParams(t, i, file, name);
      // Kousen's own limits (resolution, spp, depth) are checked when the scene loads.
      constexpr int kMax = 1 << 30;
      width_ = ps.integer("xresolution", 1280, 1, kMax);
      height_ = ps.integer("yresolution", 720, 1, kMax);
      image_.at = importedOrigin(file.string(), d.line, "Film");
      image_.width = width_, image_.height = height_;
      ps.find("filename");  // the output is named on the command line
      if (camera_) camera_ = cameraDesc(cameraFromWorld_, *cameraParams_, camera_->at);
      ps.warnUnused();
    } else if (name == "Sampler") {
      needString(t, i, file, name);
      Params ps = readParams(t, i, file, name);
      image_.spp = ps.integer("pixelsamples", 16, 1, 1 << 30);
      ps.find("seed");
      ps.warnUnused();
    } else if (name == "PixelFilter") {
      const std::string type = needString(t, i, file, name);
      Params ps = readParams(t, i, file, name);
      image_.filter = filterDesc(type, ps, file, d.line);
      ps.warnUnused();
    } else if (name == "Integrator") {
      const std::string type = needString(t, i, file, name);
      Params ps = readParams(t, i, file, name);
      if (type != "path" && type != "volpath")
        warn(file, d.line,
             fmt::format("Integrator \"{}\" is stood in for by the path tracer", type));
      else if (type == "volpath")
        warn(file, d.line,
             "Integrator \"volpath\": participating media are ignored (path tracing)");
      render_.at = importedOrigin(file.string(), d.line, "Integrator");
      render_.integrator = IntegratorKind::kPath;
      render_.maxDepth = ps.integer("maxdepth", 5, 0, 1 << 30);
      for (const char* quiet : {"regularize", "lightsampler"}) ps.find(quiet);
      ps.warnUnused();
    } else if (name == "Accelerator" || name == "ColorSpace" || name == "Option") {
      if (name != "Option") needString(t, i, file, name);
      Params ps = readParams(t, i, file, name);
      for (const char* quiet : {"maxnodeprims", "splitmethod"}) ps.find(quiet);
      if (name != "Accelerator") warn(file, d.line, fmt::format("{} is ignored", name));
    } else if (name == "MakeNamedMedium" || name == "Attribute") {
      needString(t, i, file, name);
      readParams(t, i, file, name);
      warn(file, d.line, fmt::format("{} is not supported; ignored", name));
    } else if (name == "MediumInterface") {
      needString(t, i, file, name);
      if (i < t.size() && t[i].kind == Token::Kind::kString) ++i;
      warn(file, d.line, "MediumInterface is not supported; media are ignored");
    } else {
      return false;
    }
    return true;
  }

  // What the world holds: materials, textures, lights and shapes.
  bool worldDirective(const std::string& name, const std::vector<Token>& t, size_t& i,
                      const fs::path& file, const Token& d) {
    State& s = states_.back();
    if (name == "MakeNamedMaterial") {
      const std::string material = needString(t, i, file, name);
      Params ps = readParams(t, i, file, name);
      namedMaterials_[material] = materialDesc(ps.string("type", ""), ps, file, d.line);
      ps.warnUnused();
    } else if (name == "Material") {
      const std::string type = needString(t, i, file, name);
      Params ps = readParams(t, i, file, name);
      s.material = materialDesc(type, ps, file, d.line);
      ps.warnUnused();
    } else if (name == "NamedMaterial") {
      const std::string material = needString(t, i, file, name);
      const auto it = namedMaterials_.find(material);
      if (it == namedMaterials_.end())
        fail(file, d.line, fmt::format("NamedMaterial \"{}\" was not made", material));
      s.material = it->second;
    } else if (name == "Texture") {
      const std::string texture = needString(t, i, file, name);
      const std::string kind = needString(t, i, file, name);
      const std::string type = needString(t, i, file, name);
      Params ps = readParams(t, i, file, name);
      textures_[texture] = textureValue(type, kind, ps, file, d.line);
      ps.warnUnused();
    } else if (name == "AreaLightSource") {
      const std::string type = needString(t, i, file, name);
      Params ps = readParams(t, i, file, name);
      if (type != "diffuse")
        warn(file, d.line,
             fmt::format("AreaLightSource \"{}\" is stood in for by \"diffuse\"", type));
      const Vec3 l = ps.colour("L").value_or(Vec3{1.0f}) * float(ps.number("scale", 1));
      s.areaLight = AreaLight{colourOf(l), ps.boolean("twosided", false)};
      ps.warnUnused();
    } else if (name == "LightSource") {
      const std::string type = needString(t, i, file, name);
      Params ps = readParams(t, i, file, name);
      light(type, ps, s, file, d.line);
      ps.warnUnused();
    } else if (name == "Shape") {
      const std::string type = needString(t, i, file, name);
      Params ps = readParams(t, i, file, name);
      shape(type, ps, s, file, d.line);
      ps.warnUnused();
    } else {
      return false;
    }
    return true;
  }

  // pbrt's LookAt: the camera frame (right = up × dir, a left-handed one) as camera-from-world.
  Transform lookAt(const Vec3& eye, const Vec3& target, const Vec3& up, const fs::path& file,
                   int line) {
    const Vec3 dir = normalize(target - eye);
    if (!(length(cross(normalize(up), dir)) > 0))
      fail(file, line, "LookAt: the up vector is parallel to the view direction");
    const Vec3 right = normalize(cross(normalize(up), dir)), newUp = cross(dir, right);
    Matrix4 m = Matrix4::identity();
    for (int r = 0; r < 3; ++r) {
      m.m[r][0] = right[r], m.m[r][1] = newUp[r], m.m[r][2] = dir[r], m.m[r][3] = eye[r];
    }
    Matrix4 inv;
    m.inverse(&inv);
    return {inv, m};  // camera from world
  }

  CameraDesc cameraDesc(const Transform& cameraFromWorld, const Params& ps, const Origin& at) {
    // pbrt's fov spans the shorter image side; its image right is the camera's +x (LookAt
    // makes that frame left-handed, so Kousen's window comes out mirrored).
    const double fov = ps.number("fov", 90) * std::numbers::pi / 180;
    const double aspect = double(width_) / height_;
    double top = std::tan(fov / 2), right = top * aspect;
    if (aspect < 1) right = std::tan(fov / 2), top = right / aspect;
    CameraDesc c = importedCamera(cameraFromWorld.inverse(), {1, 0, 0}, right, top);
    c.at = at;
    c.screen->at = at.child("screen");
    if (auto sw = ps.numbers("screenwindow"); sw.size() == 4) {
      const double scale = std::tan(fov / 2);
      ScreenDesc& w = *c.screen;
      const bool mirrored = w.left > w.right;
      w.left = float((mirrored ? sw[1] : sw[0]) * scale);
      w.right = float((mirrored ? sw[0] : sw[1]) * scale);
      w.bottom = float(sw[2] * scale), w.top = float(sw[3] * scale);
    }
    if (auto r = ps.number("lensradius", 0); r > 0) {
      c.aperture = float(r);
      c.focusDistance = float(ps.number("focaldistance", 1e6));
    }
    ps.find("frameaspectratio");
    return c;
  }

  FilterDesc filterDesc(const std::string& type, const Params& ps, const fs::path& file, int line) {
    using K = PixelFilter::Kind;
    const std::map<std::string, std::pair<K, double>> kinds = {{"box", {K::kBox, 0.5}},
                                                               {"triangle", {K::kTent, 2}},
                                                               {"gaussian", {K::kGaussian, 1.5}},
                                                               {"mitchell", {K::kMitchell, 2}}};
    auto it = kinds.find(type);
    if (it == kinds.end()) {
      warn(file, line, fmt::format("PixelFilter \"{}\" is stood in for by \"gaussian\"", type));
      it = kinds.find("gaussian");
    }
    const double rx = ps.number("xradius", it->second.second),
                 ry = ps.number("yradius", it->second.second);
    if (rx != ry) warn(file, line, "PixelFilter: different x and y radii; their mean is used");
    for (const char* quiet : {"sigma", "B", "C", "tau"}) ps.find(quiet);
    FilterDesc f;
    f.at = importedOrigin(file.string(), line, "PixelFilter");
    f.type = it->second.first;
    f.radius = float(0.5 * (rx + ry));
    return f;
  }

  // A colour parameter or a texture of one, as the keys of a Kousen material.
  void colourOrTexture(const Params& ps, const std::string& param, Vec3 fallback, MaterialDesc& m,
                       const fs::path& file, int line) {
    if (auto tex = ps.texture(param)) {
      const auto it = textures_.find(*tex);
      if (it == textures_.end()) fail(file, line, fmt::format("no texture named \"{}\"", *tex));
      if (it->second.constant)
        m.diffuse = it->second.constant;
      else
        m.texture = it->second.texture;
      return;
    }
    m.diffuse = colourOf(ps.colour(param).value_or(fallback));
  }

  MaterialDesc materialDesc(const std::string& type, const Params& ps, const fs::path& file,
                            int line) {
    MaterialDesc m;
    m.at = importedOrigin(file.string(), line, fmt::format("material \"{}\"", type));
    if (ps.find("normalmap")) warn(file, line, "normal maps are not supported; ignored");
    if (ps.find("displacement")) warn(file, line, "displacement is not supported; ignored");
    if (type == "diffuse") {
      colourOrTexture(ps, "reflectance", Vec3{0.5f}, m, file, line);
    } else if (type == "coateddiffuse") {
      colourOrTexture(ps, "reflectance", Vec3{0.5f}, m, file, line);
      m.coat = CoatDesc{m.at.child("coat"), float(ps.number("eta", 1.5)),
                        roughnessToAlpha(ps, "coateddiffuse")};
      for (const char* quiet : {"thickness", "maxdepth", "nsamples", "g", "albedo"}) ps.find(quiet);
    } else if (type == "conductor") {
      m.diffuse = Colour{Rgb{0.0f}, true};
      if (auto r = ps.colour("reflectance")) {
        m.reflect = colourOf(min(*r, Vec3{1.0f}));
      } else {
        m.eta = colourOf(ps.colour("eta").value_or(Vec3{0.200f, 0.924f, 1.102f}));
        m.k = colourOf(ps.colour("k").value_or(Vec3{3.912f, 2.452f, 2.142f}));
      }
      m.roughness = std::min(1.0f, roughnessToAlpha(ps, "conductor"));
    } else if (type == "dielectric" || type == "thindielectric") {
      const Vec3 eta = ps.colour("eta").value_or(Vec3{1.5f});
      if (type == "thindielectric")
        warn(file, line,
             "\"thindielectric\" is stood in for by a dielectric of index 1 (see-through)");
      m.diffuse = Colour{Rgb{0.0f}, true};
      m.transmit = Colour{Rgb{1.0f}, true};
      m.ior = type == "thindielectric" ? 1.0f : eta.y;
      m.roughness = std::min(1.0f, roughnessToAlpha(ps, "dielectric"));
    } else if (type == "interface" || type.empty() || type == "none") {
      m.diffuse = Colour{Rgb{0.0f}, true};
      m.transparency = Colour{Rgb{1.0f}, true};
    } else if (type == "diffusetransmission") {
      warn(file, line, "\"diffusetransmission\" is stood in for by its diffuse reflection");
      colourOrTexture(ps, "reflectance", Vec3{0.25f}, m, file, line);
      ps.find("transmittance");
    } else {
      warn(file, line, fmt::format("material \"{}\" is stood in for by grey diffuse 0.5", type));
      m.diffuse = Colour{Rgb{0.5f}, true};
      for (const char* quiet : {"materials", "amount", "reflectance", "roughness"}) ps.find(quiet);
    }
    ps.find("type");
    return m;
  }

  TextureValue textureValue(const std::string& type, const std::string& kind, const Params& ps,
                            const fs::path& file, int line) {
    const TextureValue grey{colourOf(Vec3{0.5f}), std::nullopt};
    if (kind == "float") {
      warn(file, line, "float textures are not supported; materials use their constant values");
      for (const char* quiet :
           {"filename", "value", "tex1", "tex2", "uscale", "vscale", "tex", "scale"})
        ps.find(quiet);
      return grey;
    }
    auto constantOf = [&](const std::string& param, float fallback) {
      if (auto tex = ps.texture(param)) {
        const auto it = textures_.find(*tex);
        if (it != textures_.end() && it->second.constant) return *it->second.constant;
        warn(file, line,
             fmt::format("'{}': a texture here is stood in for by {}", param, fallback));
        return colourOf(Vec3{fallback});
      }
      return colourOf(ps.colour(param).value_or(Vec3{fallback}));
    };
    const Origin at = importedOrigin(file.string(), line, fmt::format("texture \"{}\"", type));
    if (type == "imagemap") {
      const std::string name = ps.string("filename", "");
      if (name.empty()) fail(file, line, "imagemap: no \"string filename\"");
      const fs::path path = file.parent_path() / name;
      // A missing or unreadable picture only changes a surface's colour: it stands in as grey.
      std::string ext = path.extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      const bool readable = ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".exr" ||
                            ext == ".pfm" || ext == ".hdr" || ext == ".tga";
      std::error_code ec;
      if (!fs::is_regular_file(path, ec) || !readable) {
        warn(file, line,
             fmt::format("imagemap: '{}' {}; stood in for by grey 0.5", path.string(),
                         readable ? "does not exist" : "is not in a format Kousen reads"));
        for (const char* quiet : {"scale", "invert", "filter", "encoding", "wrap", "maxanisotropy"})
          ps.find(quiet);
        return grey;
      }
      if (ps.number("scale", 1) != 1) warn(file, line, "imagemap: 'scale' is ignored");
      if (ps.boolean("invert", false)) warn(file, line, "imagemap: 'invert' is ignored");
      for (const char* quiet : {"filter", "encoding", "wrap", "maxanisotropy"}) ps.find(quiet);
      return {std::nullopt, ImageTextureDesc{at, relative(path)}};
    }
    if (type == "checkerboard") {
      const double u = ps.number("uscale", 1), v = ps.number("vscale", 1);
      if (u != v) warn(file, line, "checkerboard: different u and v scales; their mean is used");
      if (ps.number("dimension", 2) != 2) warn(file, line, "checkerboard: only 2D is supported");
      return {std::nullopt,
              CheckerDesc{at, float(0.5 * (u + v)),
                          std::vector<Colour>{constantOf("tex1", 1), constantOf("tex2", 0)}}};
    }
    if (type == "constant") return {constantOf("value", 1), std::nullopt};
    if (type == "scale") {
      const Colour a = constantOf("tex", 1), b = constantOf("scale", 1);
      return {Colour{a.rgb * b.rgb, false}, std::nullopt};
    }
    warn(file, line, fmt::format("texture \"{}\" is stood in for by grey 0.5", type));
    return grey;
  }

  void light(const std::string& type, const Params& ps, const State& s, const fs::path& file,
             int line) {
    const float scale = float(ps.number("scale", 1));
    auto point = [&](const char* name, Vec3 fallback) {
      const auto v = ps.numbers(name);
      return v.size() == 3 ? Vec3{float(v[0]), float(v[1]), float(v[2])} : fallback;
    };
    if (ps.find("power"))
      warn(file, line, "'power' is not supported; the light keeps its own scale");
    const Origin at = importedOrigin(file.string(), line, fmt::format("light \"{}\"", type));
    const Colour inverseSquare = colourOf({0, 0, 1});
    if (type == "point") {
      lights_.push_back(PointLightDesc{at, s.ctm.point(point("from", {})),
                                       colourOf(ps.colour("I").value_or(Vec3{1.0f}) * scale),
                                       inverseSquare});
    } else if (type == "spot") {
      const Vec3 from = point("from", {}), to = point("to", {0, 0, 1});
      const double angle = ps.number("coneangle", 30), delta = ps.number("conedelta", 5);
      lights_.push_back(SpotLightDesc{at, s.ctm.point(from), s.ctm.vector(to - from),
                                      colourOf(ps.colour("I").value_or(Vec3{1.0f}) * scale),
                                      inverseSquare, float(angle),
                                      float(std::max(0.0, angle - delta))});
    } else if (type == "distant") {
      const Vec3 from = point("from", {}), to = point("to", {0, 0, 1});
      lights_.push_back(DirectionalLightDesc{
          at, s.ctm.vector(to - from), colourOf(ps.colour("L").value_or(Vec3{1.0f}) * scale)});
    } else if (type == "infinite") {
      const std::string name = ps.string("filename", "");
      if (!name.empty()) {  // pbrt-v4's equal-area square map, placed by the CTM
        const fs::path path = file.parent_path() / name;
        std::error_code ec;
        if (!fs::is_regular_file(path, ec))
          fail(file, line, fmt::format("infinite: cannot read '{}'", path.string()));
        environment_ = EnvironmentDesc{at, relative(path), scale, EnvironmentLayout::kEqualArea,
                                       transformSteps(s.ctm, at)};
      } else {
        background_ = ps.colour("L").value_or(Vec3{1.0f}) * scale;
      }
      if (ps.find("illuminance")) warn(file, line, "infinite: 'illuminance' is ignored");
    } else {
      warn(file, line, fmt::format("LightSource \"{}\" is not supported; left out", type));
      for (const char* quiet : {"I", "L", "from", "to", "filename", "fov"}) ps.find(quiet);
    }
  }

  // The material of a shape: the current one, emitting if an area light is active.
  static MaterialRef shapeMaterial(const State& s, const Origin& shape, bool backFront) {
    MaterialDesc m = s.material;
    if (m.at.file.empty()) m.at = shape.child("material");  // the default material
    if (s.areaLight) {
      using S = Material::Sides;
      m.emission = s.areaLight->radiance;
      m.emissionSides = s.areaLight->twoSided ? S::kBoth : backFront ? S::kBack : S::kFront;
    }
    return {shape.child("material"), std::move(m)};
  }

  // Inside ObjectBegin, a mesh becomes a definition its instances place.
  void addShape(ObjectDesc object) {
    if (currentObject_) {
      auto& parts = objectParts_[*currentObject_];
      if (auto* mesh = std::get_if<MeshDesc>(&object)) {
        const std::string def = fmt::format("{}#{}", *currentObject_, parts.size());
        InstanceDesc part;
        part.at = mesh->at;
        part.of = def;
        meshes_.emplace_back(def, std::move(*mesh));
        parts.push_back(std::move(part));
      } else {
        parts.push_back(std::move(object));
      }
      return;
    }
    objects_.push_back(std::move(object));
  }

  // A triangle mesh under the current transform. pbrt's front (where an area light emits) is
  // the side of the shading normals when there are normals, else of the winding, flipped by
  // ReverseOrientation (Kousen's loader keeps the winding's side through mirroring transforms, as
  // pbrt does): "face_normals" and "reverse_winding" tell the loader so.
  void addMesh(const std::vector<Vec3>& p, const std::vector<uint32_t>& idx,
               const std::vector<Vec3>& n, const std::vector<double>& uv, const State& s,
               const fs::path& file, int line) {
    for (uint32_t k : idx)
      if (k >= p.size())
        fail(file, line, fmt::format("index {} is out of range: {} vertices", k, p.size()));
    auto flat = [](const std::vector<Vec3>& v) {
      std::vector<float> out;
      for (const Vec3& x : v) out.insert(out.end(), {x.x, x.y, x.z});
      return out;
    };
    MeshDesc mesh;
    mesh.at = importedOrigin(file.string(), line, "trianglemesh");
    mesh.positions = flat(p);
    mesh.indices = std::vector<uint64_t>(idx.begin(), idx.end());
    if (!n.empty()) mesh.normals = flat(n);
    if (!uv.empty()) mesh.uvs = std::vector<float>(uv.begin(), uv.end());
    addShape(placed(std::move(mesh), s));
  }

  // A mesh object's transform, orientation and material.
  static MeshDesc placed(MeshDesc mesh, const State& s) {
    if (!s.ctm.isIdentity()) mesh.transform = transformSteps(s.ctm, mesh.at);
    mesh.faceNormals = true;
    if (s.reverse) mesh.reverseWinding = true;
    mesh.material = shapeMaterial(s, mesh.at, false);
    return mesh;
  }

  static std::vector<Vec3> vectors(const std::vector<double>& v, const Params& ps,
                                   const char* name) {
    if (v.size() % 3) ps.fail(*ps.find(name), "expected a multiple of 3 numbers");
    std::vector<Vec3> out;
    for (size_t i = 0; i + 2 < v.size(); i += 3)
      out.push_back({float(v[i]), float(v[i + 1]), float(v[i + 2])});
    return out;
  }

  void shape(const std::string& type, const Params& ps, const State& s, const fs::path& file,
             int line) {
    if (ps.find("alpha")) warn(file, line, "'alpha' (cut-outs) is not supported; ignored");
    if (type == "trianglemesh" || type == "bilinearmesh" || type == "loopsubdiv") {
      const std::vector<Vec3> p = vectors(ps.numbers("P"), ps, "P");
      std::vector<double> rawIdx = ps.numbers("indices");
      if (rawIdx.empty() && p.size() == 3 && type == "trianglemesh") rawIdx = {0, 1, 2};
      std::vector<uint32_t> idx;
      for (double k : rawIdx) {
        if (!(k >= 0) || k != std::floor(k)) fail(file, line, fmt::format("bad index {}", k));
        idx.push_back(uint32_t(k));
      }
      if (type == "bilinearmesh") {  // each patch's four corners as two triangles
        if (idx.empty() && p.size() == 4) idx = {0, 1, 2, 3};
        if (idx.size() % 4) fail(file, line, "bilinearmesh: indices come in fours");
        std::vector<uint32_t> tri;
        for (size_t q = 0; q < idx.size(); q += 4)
          tri.insert(tri.end(), {idx[q], idx[q + 1], idx[q + 3], idx[q], idx[q + 3], idx[q + 2]});
        idx = tri;
        warn(file, line, "bilinearmesh: each patch is rendered as two flat triangles");
      }
      if (type == "loopsubdiv") {
        warn(file, line, "loopsubdiv: the control mesh is rendered without subdivision");
        ps.find("levels");
      }
      if (idx.size() % 3) fail(file, line, "the number of indices is not a multiple of 3");
      std::vector<Vec3> n = ps.find("N") ? vectors(ps.numbers("N"), ps, "N") : std::vector<Vec3>{};
      std::vector<double> uv = ps.numbers("uv");
      if (uv.empty()) uv = ps.numbers("st");
      if (!n.empty() && n.size() != p.size()) {
        warn(file, line, "the normals do not match the vertices; ignored");
        n.clear();
      }
      if (!uv.empty() && uv.size() != 2 * p.size()) {
        warn(file, line, "the uv coordinates do not match the vertices; ignored");
        uv.clear();
      }
      for (const char* quiet : {"S", "faceIndices"}) ps.find(quiet);
      addMesh(p, idx, n, uv, s, file, line);
    } else if (type == "plymesh") {
      const std::string name = ps.string("filename", "");
      if (name.empty()) fail(file, line, "plymesh: no \"string filename\"");
      const fs::path path = file.parent_path() / name;
      std::error_code ec;
      if (!fs::is_regular_file(path, ec))
        fail(file, line, fmt::format("plymesh: cannot read '{}'", path.string()));
      if (ps.find("displacement")) warn(file, line, "plymesh: displacement is ignored");
      MeshDesc mesh;
      mesh.at = importedOrigin(file.string(), line, "plymesh");
      mesh.file = relative(path);
      addShape(placed(std::move(mesh), s));
    } else if (type == "sphere") {
      const float r = float(ps.number("radius", 1));
      if (ps.find("zmin") || ps.find("zmax") || ps.find("phimax"))
        warn(file, line, "a partial sphere (zmin, zmax, phimax) is rendered whole");
      const Vec3 c = s.ctm.point({0, 0, 0});
      const float sx = length(s.ctm.vector({1, 0, 0})), sy = length(s.ctm.vector({0, 1, 0})),
                  sz = length(s.ctm.vector({0, 0, 1}));
      if (std::abs(sx - sy) > 1e-4f * sx || std::abs(sx - sz) > 1e-4f * sx)
        warn(file, line, "a non-uniformly scaled sphere is rendered round (mean scale)");
      SphereDesc sphere;
      sphere.at = importedOrigin(file.string(), line, "sphere");
      sphere.center = c;
      sphere.radius = r * (sx + sy + sz) / 3;
      sphere.material = shapeMaterial(s, sphere.at, s.reverse);
      addShape(std::move(sphere));
    } else if (type == "disk" || type == "cylinder") {
      // pbrt's quadrics in their object space (the z axis), placed by the current transform;
      // ReverseOrientation turns the emitting side inwards.
      const float r = float(ps.number("radius", 1)), phiMax = float(ps.number("phimax", 360));
      const Origin at = importedOrigin(file.string(), line, type);
      const auto transform =
          s.ctm.isIdentity() ? std::nullopt : std::optional(transformSteps(s.ctm, at));
      const auto phi = phiMax < 360 ? std::optional(phiMax) : std::nullopt;
      if (type == "disk") {
        DiskDesc disk{at,
                      {0, 0, float(ps.number("height", 0))},
                      {0, 0, 1},
                      r,
                      float(ps.number("innerradius", 0)),
                      phi,
                      shapeMaterial(s, at, s.reverse),
                      transform};
        addShape(std::move(disk));
      } else {
        CylinderDesc cylinder{at,
                              {0, 0, float(ps.number("zmin", -1))},
                              {0, 0, float(ps.number("zmax", 1))},
                              r,
                              phi,
                              shapeMaterial(s, at, s.reverse),
                              transform};
        addShape(std::move(cylinder));
      }
    } else {
      warn(file, line, fmt::format("Shape \"{}\" is not supported; left out", type));
      for (const char* quiet : {"radius", "P", "filename", "indices"}) ps.find(quiet);
    }
  }

  std::string relative(const fs::path& path) const {
    return fs::path(path).lexically_relative(root_).generic_string();
  }

 private:
  fs::path root_;
  std::vector<std::string>* warnings_;
  std::map<std::string, std::vector<ObjectDesc>> objectParts_;  // ObjectBegin's shapes
  std::vector<State> states_{State{}};
  std::vector<bool> transformOnly_;
  std::map<std::string, MaterialDesc> namedMaterials_;
  std::map<std::string, TextureValue> textures_;
  std::map<std::string, Transform> namedFrames_;
  std::optional<std::string> currentObject_;
  Transform cameraFromWorld_;
  std::shared_ptr<Params> cameraParams_;
  int width_ = 1280, height_ = 720;
  std::optional<CameraDesc> camera_;
  ImageDesc image_{{}, 1280, 720, 16, std::nullopt};
  RenderDesc render_{{}, IntegratorKind::kPath, std::nullopt, 5, std::nullopt, std::nullopt};
  std::vector<ObjectDesc> objects_;
  std::vector<LightDesc> lights_;
  Named<MeshDesc> meshes_;
  std::optional<EnvironmentDesc> environment_;
  Vec3 background_{0.0f};
  std::vector<fs::path> sources_;
};

}  // namespace

SceneDescription importPbrt(const fs::path& file, std::vector<std::string>* warnings) {
  Importer importer(file.parent_path(), warnings);
  importer.parseFile(file, 0);
  return importer.result(file);
}

SceneDescription importPbrtText(const std::string& text, const fs::path& name,
                                std::vector<std::string>* warnings) {
  Importer importer(name.parent_path(), warnings);
  importer.parseText(text, name, 0);
  return importer.result(name);
}

}  // namespace kousen
