#include "kousen/scene/ply_reader.h"

#include <fmt/format.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "kousen/util/error.h"

namespace kousen {

namespace {

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

int sizeOf(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUint8:
      return 1;
    case Type::kInt16:
    case Type::kUint16:
      return 2;
    case Type::kInt32:
    case Type::kUint32:
    case Type::kFloat32:
      return 4;
    case Type::kFloat64:
      return 8;
  }
  return 0;
}

bool parseType(std::string_view s, Type* t) {
  static const std::pair<std::string_view, Type> names[] = {
      {"char", Type::kInt8},      {"int8", Type::kInt8},       {"uchar", Type::kUint8},
      {"uint8", Type::kUint8},    {"short", Type::kInt16},     {"int16", Type::kInt16},
      {"ushort", Type::kUint16},  {"uint16", Type::kUint16},   {"int", Type::kInt32},
      {"int32", Type::kInt32},    {"uint", Type::kUint32},     {"uint32", Type::kUint32},
      {"float", Type::kFloat32},  {"float32", Type::kFloat32}, {"double", Type::kFloat64},
      {"float64", Type::kFloat64}};
  for (const auto& [name, type] : names)
    if (s == name) return *t = type, true;
  return false;
}

struct Property {
  std::string name;
  Type type;
  bool isList = false;
  Type countType = Type::kUint8;
};

struct Element {
  std::string name;
  uint64_t count;
  std::vector<Property> properties;
  size_t line;  // of its header line, for messages
};

enum class Format { kAscii, kLittle, kBig };

// Reads values one at a time from the body, in whichever encoding, with bounds checks.
class Body {
 public:
  Body(const std::string& data, size_t begin, Format format, const std::string& file, size_t line)
      : data_(data), pos_(begin), format_(format), file_(file), line_(line) {}

  double read(Type t) {
    if (format_ == Format::kAscii) return readAscii(t);
    const int n = sizeOf(t);
    if (pos_ + n > data_.size()) fail("the file ends early (truncated)");
    uint8_t bytes[8];
    std::memcpy(bytes, data_.data() + pos_, n);
    pos_ += n;
    if ((format_ == Format::kBig) == (std::endian::native == std::endian::little))
      std::reverse(bytes, bytes + n);
    switch (t) {
      case Type::kInt8:
        return int8_t(bytes[0]);
      case Type::kUint8:
        return bytes[0];
      case Type::kInt16:
        return load<int16_t>(bytes);
      case Type::kUint16:
        return load<uint16_t>(bytes);
      case Type::kInt32:
        return load<int32_t>(bytes);
      case Type::kUint32:
        return load<uint32_t>(bytes);
      case Type::kFloat32:
        return load<float>(bytes);
      case Type::kFloat64:
        return load<double>(bytes);
    }
    return 0;
  }
  size_t remaining() const { return data_.size() - pos_; }
  // A list's length, checked against what is left of the file.
  size_t listLength(const Property& p) {
    const double n = read(p.countType);
    if (!(n >= 0) || n > double(remaining()) || n != std::floor(n))
      fail(fmt::format("a '{}' list claims {} entries", p.name, n));
    return size_t(n);
  }
  // Reads past one value or one whole list.
  void skip(const Property& p) {
    if (!p.isList) {
      read(p.type);
      return;
    }
    for (size_t k = listLength(p); k > 0; --k) read(p.type);
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(format_ == Format::kAscii ? fmt::format("{}:{}: {}", file_, line_, what)
                                               : fmt::format("{}: byte {}: {}", file_, pos_, what));
  }

 private:
  template <class T>
  static T load(const uint8_t* b) {
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  double readAscii(Type t) {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= data_.size()) fail("the file ends early (truncated)");
    const char* begin = data_.data() + pos_;
    const char* end = data_.data() + data_.size();
    double v = 0;
    std::from_chars_result r;
    if (t == Type::kFloat32 || t == Type::kFloat64) {
      r = std::from_chars(begin, end, v);
    } else {
      int64_t i = 0;
      r = std::from_chars(begin, end, i);
      v = double(i);
    }
    if (r.ec != std::errc() || (r.ptr < end && !std::isspace(static_cast<unsigned char>(*r.ptr))))
      fail(fmt::format(
          "expected a number, got '{}'",
          std::string_view(begin, std::min<size_t>(20, size_t(end - begin)))
              .substr(0, std::string_view(begin, size_t(end - begin)).find_first_of(" \t\r\n"))));
    pos_ = size_t(r.ptr - data_.data());
    return v;
  }

  const std::string& data_;
  size_t pos_;
  Format format_;
  const std::string& file_;
  size_t line_;
};

}  // namespace

MeshFile readPly(const std::filesystem::path& path) {
  const std::string name = path.string();
  checkReadableFile(path, "mesh");
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string data = ss.str();
  auto fail = [&](size_t line, const std::string& what) -> void {
    throw InputError(fmt::format("{}:{}: {}", name, line, what));
  };

  // Header.
  if (!data.starts_with("ply\n") && !data.starts_with("ply\r\n"))
    fail(1, "not a PLY file (no 'ply' magic)");
  size_t pos = data.find('\n') + 1, line = 1;
  Format format = Format::kAscii;
  bool haveFormat = false;
  std::vector<Element> elements;
  while (true) {
    ++line;
    const size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) fail(line, "the header has no 'end_header'");
    std::string_view text(data.data() + pos, eol - pos);
    pos = eol + 1;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    std::istringstream words{std::string(text)};
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") break;
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      std::string f, version;
      words >> f >> version;
      if (f == "ascii")
        format = Format::kAscii;
      else if (f == "binary_little_endian")
        format = Format::kLittle;
      else if (f == "binary_big_endian")
        format = Format::kBig;
      else
        fail(line, fmt::format("unknown format '{}'", f));
      haveFormat = true;
    } else if (keyword == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      const auto r = std::from_chars(count.data(), count.data() + count.size(), e.count);
      if (e.name.empty() || r.ec != std::errc() || r.ptr != count.data() + count.size())
        fail(line, fmt::format("bad element line '{}'", text));
      e.line = line;
      elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (elements.empty()) fail(line, "a property before any element");
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string countType, itemType;
        words >> countType >> itemType >> p.name;
        p.isList = true;
        if (!parseType(countType, &p.countType) || !parseType(itemType, &p.type) || p.name.empty())
          fail(line, fmt::format("bad list property '{}'", text));
      } else {
        words >> p.name;
        if (!parseType(type, &p.type) || p.name.empty())
          fail(line, fmt::format("bad property '{}'", text));
      }
      elements.back().properties.push_back(p);
    } else {
      fail(line, fmt::format("unknown header line '{}'", text));
    }
  }
  if (!haveFormat) fail(line, "the header has no 'format' line");

  // Counts must fit the file before anything is reserved: a binary instance takes at least
  // the sum of its fixed sizes, an ascii one at least two characters per value.
  const size_t bodySize = data.size() - pos;
  for (const Element& e : elements) {
    uint64_t minBytes = 0;
    for (const Property& p : e.properties)
      minBytes +=
          format == Format::kAscii ? 2 : uint64_t(p.isList ? sizeOf(p.countType) : sizeOf(p.type));
    if (minBytes > 0 && e.count > bodySize / minBytes)
      fail(e.line,
           fmt::format("element '{}' claims {} entries, more than the file's {} bytes can hold",
                       e.name, e.count, bodySize));
  }

  MeshFile out;
  out.files.push_back(path);
  auto mesh = std::make_shared<TriangleMesh>();
  Body body(data, pos, format, name, line + 1);
  uint64_t vertexCount = 0;
  bool haveVertices = false;
  auto checkIndex = [&](double i, const char* what) {
    if (!(i >= 0 && i < double(vertexCount)) || i != std::floor(i))
      body.fail(fmt::format("{} refers to vertex {}, but the file has {}", what, i, vertexCount));
    return uint32_t(i);
  };
  for (const Element& e : elements) {
    if (e.name == "vertex") {
      int xyz[3] = {-1, -1, -1}, n[3] = {-1, -1, -1}, uv[2] = {-1, -1};
      for (int i = 0; i < int(e.properties.size()); ++i) {
        const std::string& p = e.properties[i].name;
        if (e.properties[i].isList) continue;
        if (p == "x") xyz[0] = i;
        if (p == "y") xyz[1] = i;
        if (p == "z") xyz[2] = i;
        if (p == "nx") n[0] = i;
        if (p == "ny") n[1] = i;
        if (p == "nz") n[2] = i;
        if (p == "u" || p == "s" || p == "texture_u" || p == "texture_s") uv[0] = i;
        if (p == "v" || p == "t" || p == "texture_v" || p == "texture_t") uv[1] = i;
      }
      if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
        fail(e.line, "the vertex element lacks x, y or z");
      const bool hasNormals = n[0] >= 0 && n[1] >= 0 && n[2] >= 0,
                 hasUvs = uv[0] >= 0 && uv[1] >= 0;
      vertexCount = e.count;
      haveVertices = true;
      mesh->positions.reserve(e.count);
      std::vector<double> values(e.properties.size());
      for (uint64_t v = 0; v < e.count; ++v) {
        for (size_t i = 0; i < e.properties.size(); ++i) {
          const Property& p = e.properties[i];
          if (p.isList)
            body.skip(p);
          else
            values[i] = body.read(p.type);
        }
        const Vec3 pos{float(values[xyz[0]]), float(values[xyz[1]]), float(values[xyz[2]])};
        if (!isFinite(pos)) body.fail(fmt::format("vertex {} has a non-finite coordinate", v));
        mesh->positions.push_back(pos);
        if (hasNormals)
          mesh->normals.push_back({float(values[n[0]]), float(values[n[1]]), float(values[n[2]])});
        if (hasUvs) mesh->uvs.push_back({float(values[uv[0]]), float(values[uv[1]])});
      }
    } else if (e.name == "face" || e.name == "tristrips") {
      if (!haveVertices) fail(e.line, fmt::format("'{}' comes before the vertex element", e.name));
      int list = -1;
      for (int i = 0; i < int(e.properties.size()); ++i)
        if (e.properties[i].isList &&
            (e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index"))
          list = i;
      if (list < 0) fail(e.line, fmt::format("'{}' has no vertex_indices list", e.name));
      std::vector<uint32_t> ids;
      for (uint64_t f = 0; f < e.count; ++f) {
        ids.clear();
        for (int i = 0; i < int(e.properties.size()); ++i) {
          const Property& p = e.properties[i];
          if (i != list) {
            body.skip(p);
            continue;
          }
          for (size_t k = body.listLength(p); k > 0; --k) {
            const double idx = body.read(p.type);
            // A restart is −1, which writers of unsigned 32-bit indices store as 2³² − 1 (no
            // vertex can have that index: the count is checked against the file's size).
            if (e.name == "tristrips" &&
                (idx == -1 || (p.type == Type::kUint32 && idx == 0xFFFFFFFFu))) {
              ids.push_back(UINT32_MAX);  // restart
              continue;
            }
            ids.push_back(checkIndex(idx, e.name == "face" ? "a face" : "a triangle strip"));
          }
        }
        if (e.name == "face") {
          for (size_t k = 1; k + 1 < ids.size(); ++k)
            mesh->indices.insert(mesh->indices.end(), {ids[0], ids[k], ids[k + 1]});
        } else {
          size_t start = 0;  // strip restarts after each −1
          for (size_t k = 0; k <= ids.size(); ++k) {
            if (k < ids.size() && ids[k] != UINT32_MAX) continue;
            for (size_t i = start; i + 2 < k; ++i) {
              uint32_t a = ids[i], b = ids[i + 1], c = ids[i + 2];
              if ((i - start) % 2 == 1) std::swap(a, b);
              if (a == b || b == c || a == c) continue;
              mesh->indices.insert(mesh->indices.end(), {a, b, c});
            }
            start = k + 1;
          }
        }
      }
    } else if (!e.properties.empty()) {  // an element without properties takes no bytes
      for (uint64_t i = 0; i < e.count; ++i)
        for (const Property& p : e.properties) body.skip(p);
    }
  }
  if (mesh->indices.empty()) throw InputError(fmt::format("{}: contains no triangles", name));
  out.triangleMaterial.assign(mesh->triangleCount(), -1);
  out.mesh = std::move(mesh);
  return out;
}

}  // namespace kousen
