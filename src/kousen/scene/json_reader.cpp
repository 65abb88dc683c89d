#include "kousen/scene/json_reader.h"

#include <fmt/format.h>

#include <type_traits>

#include "kousen/scene/json_node.h"
#include "kousen/util/error.h"

namespace kousen {

namespace {

template <class T>
inline constexpr bool kIsOptional = false;
template <class T>
inline constexpr bool kIsOptional<std::optional<T>> = true;

// Collects the keys a struct lists, for JsonNode::allowKeys.
struct KeyList {
  std::vector<std::string_view> keys;
  template <class T, class... C>
  void operator()(std::string_view key, T&, const C&...) {
    keys.push_back(key);
  }
};

template <class S>
concept Described = requires(S& s, KeyList& v) {
  S::fields(s, v);
};

// The keys of S, with "type" first when S is read as an alternative of a variant.
template <class S, bool kTyped>
const std::vector<std::string_view>& keysOf() {
  static const std::vector<std::string_view> keys = [] {
    KeyList list;
    if (kTyped) list.keys.push_back("type");
    S s{};
    S::fields(s, list);
    return list.keys;
  }();
  return keys;
}

Origin originOf(const JsonNode& n) { return {n.file(), n.path()}; }

struct In {
  // Reads each key a struct lists: required unless it is optional.
  struct Fields {
    const JsonNode& n;
    template <class T, class... C>
    void operator()(std::string_view key, T& field, const C&...) const {
      if constexpr (kIsOptional<T>) {
        if (auto child = n.find(key)) read(*child, field.emplace());
      } else {
        read(n[key], field);
      }
    }
  };

  static void read(const JsonNode& n, float& v) { v = n.number(); }
  static void read(const JsonNode& n, int64_t& v) { v = n.integer(); }
  static void read(const JsonNode& n, uint64_t& v) { v = n.unsignedInteger(); }
  static void read(const JsonNode& n, bool& v) { v = n.boolean(); }
  static void read(const JsonNode& n, std::string& v) { v = n.string(); }
  static void read(const JsonNode& n, Vec3& v) { v = n.vec3(); }
  static void read(const JsonNode& n, Vec2& v) { v = n.vec2(); }

  static void read(const JsonNode& n, Colour& c) {
    if (n.json().is_number()) {
      c = {Rgb{n.number()}, true};
    } else {
      const Vec3 v = n.vec3();
      c = {{v.x, v.y, v.z}, false};
    }
  }

  template <class E>
  requires std::is_enum_v<E>
  static void read(const JsonNode& n, E& e) {
    const std::string name = n.string();
    const auto value = valueNamed<E>(name);
    if (!value) n.fail(unknownNameMessage(Names<E>::kWhat, name, namesOf<E>()));
    e = *value;
  }

  template <class T>
  static void read(const JsonNode& n, std::vector<T>& v) {
    v.resize(n.size());
    for (size_t i = 0; i < v.size(); ++i) read(n[i], v[i]);
  }

  template <class T>
  static void read(const JsonNode& n, Named<T>& v) {
    n.expectObject();
    for (const auto& [name, unused] : n.json().items()) {
      v.emplace_back(name, T{});
      read(n[name], v.back().second);
    }
  }

  template <Described S, bool kTyped = false>
  static void read(const JsonNode& n, S& s) {
    n.allowKeys(keysOf<S, kTyped>());
    s.at = originOf(n);
    S::fields(s, Fields{n});
  }

  // An object whose "type" picks the alternative.
  template <class... Ts>
  static void read(const JsonNode& n, std::variant<Ts...>& v) {
    const JsonNode typeNode = n["type"];
    const std::string type = typeNode.string();
    const bool known =
        ((Ts::kType == type && (read<Ts, true>(n, v.template emplace<Ts>()), true)) || ...);
    if (!known)
      typeNode.fail(unknownNameMessage(kKindOf<std::variant<Ts...>>, type,
                                       VariantNames<std::variant<Ts...>>::kAll));
  }

  static void read(const JsonNode& n, MaterialRef& m) {
    m.at = originOf(n);
    if (n.json().is_string()) {
      m.ref = n.string();
    } else if (n.json().is_object()) {
      read(n, m.ref.emplace<MaterialDesc>());
    } else {
      n.fail("expected a material name or an inline material object");
    }
  }

  static void read(const JsonNode& n, FilterDesc& f) {
    if (!n.json().is_string()) return read<FilterDesc>(n, f);
    f.at = originOf(n);
    f.named = true;
    read(n, f.type);
  }

  static void read(const JsonNode& op, TransformStep& t) {
    op.expectObject();
    t.at = originOf(op);
    if (op.json().size() != 1)
      op.fail(
          "each transform step is an object with exactly one of 'scale', 'rotate', 'translate', "
          "'matrix'");
    static constexpr std::string_view kSteps[] = {"scale", "rotate", "translate", "matrix"};
    op.allowKeys(kSteps);
    if (auto s = op.find("scale")) {
      const bool uniform = s->json().is_number();
      t.step = ScaleStep{uniform ? Vec3{s->number()} : s->vec3(), uniform};
    } else if (auto r = op.find("rotate")) {
      read(*r, t.step.emplace<RotateStep>());
    } else if (auto d = op.find("translate")) {
      t.step = TranslateStep{d->vec3()};
    } else {
      const JsonNode m = op["matrix"];
      if (m.size() != 4) m.fail("expected 4 rows of 4 numbers");
      MatrixStep step;
      for (size_t r = 0; r < 4; ++r) {
        if (m[r].size() != 4) m[r].fail("expected a row of 4 numbers");
        for (size_t c = 0; c < 4; ++c) step.m.m[r][c] = m[r][c].number();
      }
      t.step = step;
    }
  }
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

SceneDescription readSceneJson(const nlohmann::json& json, const std::string& fileName) {
  SceneDescription d;
  In::read(JsonNode(json, "", fileName), d);
  return d;
}

nlohmann::json parseSceneJson(const std::string& text, const std::string& fileName) {
  try {
    return nlohmann::json::parse(text, nullptr, true, /*ignore_comments=*/false);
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
}

SceneDescription readSceneJson(const std::string& text, const std::string& fileName) {
  return readSceneJson(parseSceneJson(text, fileName), fileName);
}

}  // namespace kousen
