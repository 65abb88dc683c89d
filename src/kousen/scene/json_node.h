#pragma once
// A JSON value that knows where it is (file and JSON path such as `objects[3].radius`), so that
// every check can fail with a message naming the culprit.

#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "kousen/math/vec.h"
#include "kousen/scene/limits.h"

namespace kousen {

class JsonNode {
 public:
  JsonNode(const nlohmann::json& value, std::string path, const std::string& file)
      : value_(&value), path_(std::move(path)), file_(&file) {}

  [[noreturn]] void fail(const std::string& what) const;
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  const nlohmann::json& json() const { return *value_; }

  // Objects. Every object reader lists the keys it understands; anything else is a typo.
  void expectObject() const;
  void allowKeys(std::span<const std::string_view> keys) const;
  bool has(std::string_view key) const;
  JsonNode operator[](std::string_view key) const;  // required key
  std::optional<JsonNode> find(std::string_view key) const;

  // Arrays.
  void expectArray() const;
  size_t size() const;
  JsonNode operator[](size_t index) const;

  // Scalars, each checked for its type (numbers also for finiteness and for kMaxMagnitude);
  // ranges are validate()'s.
  float number() const;
  int64_t integer() const;
  uint64_t unsignedInteger() const;
  bool boolean() const;
  std::string string() const;
  Vec3 vec3() const;
  Vec2 vec2() const;

 private:
  std::string typeName() const;
  std::string childPath(std::string_view key) const;

  const nlohmann::json* value_;
  std::string path_;
  const std::string* file_;
};

}  // namespace kousen
