#include "kousen/scene/json_node.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "kousen/util/error.h"

namespace kousen {

namespace {

size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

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

void JsonNode::allowKeys(std::initializer_list<std::string_view> keys) const {
  expectObject();
  for (const auto& [key, unused] : value_->items()) {
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
    std::string_view best;
    size_t bestDistance = std::numeric_limits<size_t>::max();
    for (std::string_view k : keys) {
      const size_t d = editDistance(key, k);
      if (d < bestDistance) bestDistance = d, best = k;
    }
    std::string allowed;
    for (std::string_view k : keys)
      allowed += fmt::format("{}'{}'", allowed.empty() ? "" : ", ", k);
    if (bestDistance <= 2)
      JsonNode(value_->at(key), childPath(key), *file_)
          .fail(fmt::format("unknown key '{}' (did you mean '{}'?)", key, best));
    JsonNode(value_->at(key), childPath(key), *file_)
        .fail(fmt::format("unknown key '{}'; allowed here: {}", key, allowed));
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

float JsonNode::numberInRange(float lo, float hi, bool loOpen) const {
  const float v = number();
  if (loOpen ? !(v > lo) : !(v >= lo))
    fail(fmt::format("must be {} {}, got {}", loOpen ? ">" : "≥", lo, v));
  if (!(v <= hi)) fail(fmt::format("must be ≤ {}, got {}", hi, v));
  return v;
}

int JsonNode::integer(int lo, int hi) const {
  if (!value_->is_number_integer())
    fail(fmt::format("expected an integer, got {}",
                     value_->is_number() ? value_->dump() : typeName()));
  const auto v = value_->get<int64_t>();
  if (v < lo || v > hi) fail(fmt::format("must be between {} and {}, got {}", lo, hi, v));
  return int(v);
}

uint64_t JsonNode::unsignedInteger() const {
  if (!value_->is_number_integer() ||
      (value_->is_number_integer() && !value_->is_number_unsigned() && value_->get<int64_t>() < 0))
    fail(fmt::format("expected a non-negative integer, got {}",
                     value_->is_number() ? value_->dump() : typeName()));
  return value_->get<uint64_t>();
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

Vec3 JsonNode::nonZeroVec3() const {
  const Vec3 v = vec3();
  if (!(dot(v, v) > 0)) fail("must not be the zero vector");
  return v;
}

Rgb JsonNode::colour(float hi) const {
  if (value_->is_number()) return Rgb{numberInRange(0, hi)};  // a grey given as one number
  const Vec3 v = vec3();
  const Rgb c{v.x, v.y, v.z};
  for (size_t i = 0; i < 3; ++i)
    if (!(c[int(i)] >= 0 && c[int(i)] <= hi))
      (*this)[i].fail(hi == kMaxMagnitude
                          ? fmt::format("colour components must be ≥ 0, got {}", c[int(i)])
                          : fmt::format("must be between 0 and {}, got {}", hi, c[int(i)]));
  return c;
}

Vec2 JsonNode::vec2() const {
  if (!value_->is_array() || value_->size() != 2)
    fail(fmt::format("expected an array of 2 numbers, got {}",
                     value_->is_array() ? fmt::format("{} elements", value_->size()) : typeName()));
  return {(*this)[size_t{0}].number(), (*this)[1].number()};
}

}  // namespace kousen
