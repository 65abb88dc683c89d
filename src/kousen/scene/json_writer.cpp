#include "kousen/scene/json_writer.h"

#include <charconv>
#include <cstdlib>
#include <type_traits>

namespace kousen {

namespace {

using Json = nlohmann::ordered_json;

template <class T>
inline constexpr bool kIsOptional = false;
template <class T>
inline constexpr bool kIsOptional<std::optional<T>> = true;

template <class S>
concept Described = requires(const S& s) {
  s.at;
};

struct Out {
  // Writes each key a struct lists, leaving out the optional ones it does not have.
  struct Fields {
    Json& o;
    template <class T, class... C>
    void operator()(std::string_view key, const T& field, const C&...) const {
      if constexpr (kIsOptional<T>) {
        if (field) o[std::string(key)] = write(*field);
      } else {
        o[std::string(key)] = write(field);
      }
    }
  };

  // The double nearest the shortest decimal that reads back as this float: 0.1f is written
  // "0.1", not 0.10000000149011612.
  static Json write(float v) {
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, v).ptr;
    *end = 0;
    return std::strtod(text, nullptr);
  }
  static Json write(int64_t v) { return v; }
  static Json write(uint64_t v) { return v; }
  static Json write(bool v) { return v; }
  static Json write(const std::string& v) { return v; }
  static Json write(const Vec3& v) { return Json::array({write(v.x), write(v.y), write(v.z)}); }
  static Json write(const Vec2& v) { return Json::array({write(v.x), write(v.y)}); }
  static Json write(const Colour& c) {
    if (c.grey) return write(c.rgb.r);
    return Json::array({write(c.rgb.r), write(c.rgb.g), write(c.rgb.b)});
  }

  template <class E>
  requires std::is_enum_v<E>
  static Json write(E e) { return std::string(nameOf(e)); }

  template <class T>
  static Json write(const std::vector<T>& v) {
    Json a = Json::array();
    for (const T& x : v) a.push_back(write(x));
    return a;
  }

  template <class T>
  static Json write(const Named<T>& v) {
    Json o = Json::object();
    for (const auto& [name, x] : v) o[name] = write(x);
    return o;
  }

  template <Described S>
  static Json write(const S& s) {
    Json o = Json::object();
    S::fields(s, Fields{o});
    return o;
  }

  // An alternative of a variant, with its "type" first.
  template <class... Ts>
  static Json write(const std::variant<Ts...>& v) {
    return std::visit(
        [](const auto& a) {
          Json o = {{"type", std::string(a.kType)}};
          o.update(write(a));
          return o;
        },
        v);
  }

  static Json write(const MaterialRef& m) {
    return std::visit([](const auto& r) { return write(r); }, m.ref);
  }

  static Json write(const FilterDesc& f) {
    if (f.named) return write(f.type);
    return write<FilterDesc>(f);
  }

  static Json write(const TransformStep& t) {
    return std::visit(
        [](const auto& step) -> Json {
          using T = std::decay_t<decltype(step)>;
          if constexpr (std::is_same_v<T, ScaleStep>) {
            return {{"scale", step.uniform ? write(step.factors.x) : write(step.factors)}};
          } else if constexpr (std::is_same_v<T, RotateStep>) {
            return {{"rotate", write<RotateStep>(step)}};
          } else if constexpr (std::is_same_v<T, TranslateStep>) {
            return {{"translate", write(step.offset)}};
          } else {
            Json rows = Json::array();
            for (const auto& row : step.m.m)
              rows.push_back({write(row[0]), write(row[1]), write(row[2]), write(row[3])});
            return {{"matrix", rows}};
          }
        },
        t.step);
  }
};

}  // namespace

Json writeSceneJson(const SceneDescription& scene) { return Out::write(scene); }

}  // namespace kousen
