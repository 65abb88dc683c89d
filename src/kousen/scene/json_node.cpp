#include "kousen/scene/json_node.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "kousen/util/error.h"
#include "kousen/util/names.h"

namespace kousen {

void JsonNode::fail(const std::string& what) const {
  throw InputError(fmt::format("{}: {}: {}", *file_, path_.empty() ? "(top level)" : path_, what));
}

std::string JsonNode::typeName() const {
  switch (value_->type()) {
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array:
      return "an array";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::null:
      return "null";
    default:
      return "a number";
  }
}

std::string JsonNode::childPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

void JsonNode::expectObject() const {
  if (!value_->is_object()) fail(fmt::format("expected an object, got {}", typeName()));
}

void JsonNode::allowKeys(std::span<const std::string_view> keys) const {
  expectObject();
  for (const auto& [key, unused] : value_->items()) {
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
    const JsonNode culprit(value_->at(key), childPath(key), *file_);
    if (const auto guess = closestName(key, keys))
      culprit.fail(fmt::format("unknown key '{}' (did you mean '{}'?)", key, *guess));
    std::string allowed;
    for (std::string_view k : keys)
      allowed += fmt::format("{}'{}'", allowed.empty() ? "" : ", ", k);
    culprit.fail(fmt::format("unknown key '{}'; allowed here: {}", key, allowed));
  }
}

bool JsonNode::has(std::string_view key) const {
  return value_->is_object() && value_->contains(key);
}

JsonNode JsonNode::operator[](std::string_view key) const {
  expectObject();
  auto it = value_->find(key);
  if (it == value_->end()) fail(fmt::format("missing required key '{}'", key));
  return {*it, childPath(key), *file_};
}

std::optional<JsonNode> JsonNode::find(std::string_view key) const {
  expectObject();
  auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonNode(*it, childPath(key), *file_);
}

void JsonNode::expectArray() const {
  if (!value_->is_array()) fail(fmt::format("expected an array, got {}", typeName()));
}

size_t JsonNode::size() const {
  expectArray();
  return value_->size();
}

JsonNode JsonNode::operator[](size_t index) const {
  expectArray();
  return {(*value_)[index], fmt::format("{}[{}]", path_, index), *file_};
}

float JsonNode::number() const {
  if (!value_->is_number()) fail(fmt::format("expected a number, got {}", typeName()));
  const double v = value_->get<double>();
  if (!std::isfinite(v) || std::abs(v) > kMaxMagnitude)
    fail(fmt::format("expected a finite number of magnitude at most 1e18, got {}", value_->dump()));
  return float(v);
}

int64_t JsonNode::integer() const {
  if (!value_->is_number_integer())
    fail(fmt::format("expected an integer, got {}",
                     value_->is_number() ? value_->dump() : typeName()));
  if (value_->is_number_unsigned() && value_->get<uint64_t>() > uint64_t(INT64_MAX))
    fail(fmt::format("{} is too large", value_->dump()));
  return value_->get<int64_t>();
}

uint64_t JsonNode::unsignedInteger() const {
  if (!value_->is_number_integer() ||
      (value_->is_number_integer() && !value_->is_number_unsigned() && value_->get<int64_t>() < 0))
    fail(fmt::format("expected a non-negative integer, got {}",
                     value_->is_number() ? value_->dump() : typeName()));
  return value_->get<uint64_t>();
}

bool JsonNode::boolean() const {
  if (!value_->is_boolean()) fail("expected true or false");
  return value_->get<bool>();
}

std::string JsonNode::string() const {
  if (!value_->is_string()) fail(fmt::format("expected a string, got {}", typeName()));
  return value_->get<std::string>();
}

Vec3 JsonNode::vec3() const {
  if (!value_->is_array() || value_->size() != 3)
    fail(fmt::format("expected an array of 3 numbers, got {}",
                     value_->is_array() ? fmt::format("{} elements", value_->size()) : typeName()));
  return {(*this)[size_t{0}].number(), (*this)[1].number(), (*this)[2].number()};
}

Vec2 JsonNode::vec2() const {
  if (!value_->is_array() || value_->size() != 2)
    fail(fmt::format("expected an array of 2 numbers, got {}",
                     value_->is_array() ? fmt::format("{} elements", value_->size()) : typeName()));
  return {(*this)[size_t{0}].number(), (*this)[1].number()};
}

}  // namespace kousen
