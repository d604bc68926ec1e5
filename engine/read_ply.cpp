// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/read_ply.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <optional>
#include <vector>

#include "engine/error.h"
#include "engine/text_scanner.h"

namespace plinth {
namespace {

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<Type> parse_type(std::string_view name) {
  if (name == "char" || name == "int8") return Type::kInt8;
  if (name == "uchar" || name == "uint8") return Type::kUint8;
  if (name == "short" || name == "int16") return Type::kInt16;
  if (name == "ushort" || name == "uint16") return Type::kUint16;
  if (name == "int" || name == "int32") return Type::kInt32;
  if (name == "uint" || name == "uint32") return Type::kUint32;
  if (name == "float" || name == "float32") return Type::kFloat32;
  if (name == "double" || name == "float64") return Type::kFloat64;
  return std::nullopt;
}

size_t type_size(Type t) {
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

struct Property {
  std::string name;
  Type type = Type::kFloat32;
  bool is_list = false;
  Type count_type = Type::kUint8;
};

struct Element {
  std::string name;
  int64_t count = 0;
  std::vector<Property> properties;
};

// reads values of a binary body with bounds checks and the file's byte order
class BinaryReader {
 public:
  BinaryReader(std::string_view body, bool big_endian, const std::string& path)
      : body_(body), swap_(big_endian != (std::endian::native == std::endian::big)), path_(path) {}

  double read(Type t, const std::string& where) {
    const size_t n = type_size(t);
    if (pos_ + n > body_.size()) {
      throw InputError(path_, "file ends inside " + where + " (truncated)");
    }
    unsigned char raw[8];
    std::memcpy(raw, body_.data() + pos_, n);
    pos_ += n;
    if (swap_) {
      for (size_t k = 0; k < n / 2; ++k) {
        std::swap(raw[k], raw[n - 1 - k]);
      }
    }
    switch (t) {
      case Type::kInt8:
        return static_cast<int8_t>(raw[0]);
      case Type::kUint8:
        return raw[0];
      case Type::kInt16: {
        int16_t v;
        std::memcpy(&v, raw, 2);
        return v;
      }
      case Type::kUint16: {
        uint16_t v;
        std::memcpy(&v, raw, 2);
        return v;
      }
      case Type::kInt32: {
        int32_t v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      case Type::kUint32: {
        uint32_t v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      case Type::kFloat32: {
        float v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      case Type::kFloat64: {
        double v;
        std::memcpy(&v, raw, 8);
        return v;
      }
    }
    return 0;
  }
  size_t remaining() const { return body_.size() - pos_; }

 private:
  std::string_view body_;
  bool swap_;
  const std::string& path_;
  size_t pos_ = 0;
};

}  // namespace

Soup read_ply(std::string_view bytes, const std::string& path) {
  // the magic line
  if (bytes.substr(0, 3) != "ply" || bytes.size() < 4 || (bytes[3] != '\n' && bytes[3] != '\r')) {
    throw InputError(path, "not a PLY file: it does not start with the line 'ply'");
  }
  const size_t header_end = bytes.find("end_header");
  if (header_end == std::string_view::npos) {
    throw InputError(path, "PLY header has no 'end_header' line (truncated or not PLY)");
  }
  size_t body_start = bytes.find('\n', header_end);
  body_start = body_start == std::string_view::npos ? bytes.size() : body_start + 1;

  // header lines: format, elements with their properties, obj_info grid size
  TextScanner h(bytes.substr(0, header_end), path, /*hash_comments=*/false);
  h.skip_line();
  std::string format;
  std::vector<Element> elements;
  int64_t num_cols = 0;
  int64_t num_rows = 0;
  while (h.skip_blank_lines()) {
    const std::string_view key = h.next_token();
    if (key == "format") {
      format = std::string(h.next_token_on_line());
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
        h.fail("unknown PLY format '" + format + "'");
      }
    } else if (key == "element") {
      Element& e = elements.emplace_back();
      e.name = std::string(h.next_token_on_line());
      e.count = h.next_int_on_line("the element count", 0, INT32_MAX);
    } else if (key == "property") {
      if (elements.empty()) {
        h.fail("a property before any element");
      }
      Property p;
      std::string_view t = h.next_token_on_line();
      if (t == "list") {
        p.is_list = true;
        const auto ct = parse_type(h.next_token_on_line());
        if (!ct || *ct == Type::kFloat32 || *ct == Type::kFloat64) {
          h.fail("a list property needs an integer count type");
        }
        p.count_type = *ct;
        t = h.next_token_on_line();
      }
      const auto vt = parse_type(t);
      if (!vt) {
        h.fail("unknown property type '" + std::string(t.substr(0, 40)) + "'");
      }
      p.type = *vt;
      p.name = std::string(h.next_token_on_line());
      elements.back().properties.push_back(p);
    } else if (key == "obj_info") {
      const std::string_view what = h.next_token_on_line();
      if (what == "num_cols") {
        num_cols = h.next_int_on_line("num_cols", 0, INT32_MAX);
      } else if (what == "num_rows") {
        num_rows = h.next_int_on_line("num_rows", 0, INT32_MAX);
      }
    } else if (key != "comment") {
      h.fail("unknown PLY header line '" + std::string(key.substr(0, 40)) + "'");
    }
    h.skip_line();
  }
  if (format.empty()) {
    throw InputError(path, "PLY header has no 'format' line");
  }

  // locate the vertex coordinates and the face index list
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  int xyz[3] = {-1, -1, -1};
  int face_list = -1;
  for (const Element& e : elements) {
    if (e.name == "vertex") {
      vertex = &e;
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const std::string& n = e.properties[k].name;
        const int axis = n == "x" ? 0 : n == "y" ? 1 : n == "z" ? 2 : -1;
        if (axis >= 0 && !e.properties[k].is_list) {
          xyz[axis] = static_cast<int>(k);
        }
      }
    } else if (e.name == "face") {
      face = &e;
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
          face_list = static_cast<int>(k);
        }
      }
    }
  }
  if (!vertex || xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) {
    throw InputError(path, "PLY has no vertex element with x, y and z properties");
  }
  if (face && face->count > 0 && face_list < 0) {
    throw InputError(path, "PLY face element has no vertex_indices list");
  }

  // a binary body must at least hold each element's fixed-size part: refuse lying counts early
  const std::string_view body = bytes.substr(body_start);
  const bool ascii = format == "ascii";
  if (!ascii) {
    uint64_t need = 0;
    for (const Element& e : elements) {
      uint64_t record = 0;
      for (const Property& p : e.properties) {
        record += p.is_list ? type_size(p.count_type) : type_size(p.type);
      }
      need += record * static_cast<uint64_t>(e.count);
    }
    if (need > body.size()) {
      throw InputError(path, "the header's element counts need at least " + std::to_string(need) +
                                 " bytes of data, but only " + std::to_string(body.size()) +
                                 " follow (truncated, or the header lies)");
    }
  } else if (static_cast<uint64_t>(vertex->count) * 6 > body.size() + 6) {
    throw InputError(path, "the header declares " + std::to_string(vertex->count) +
                               " vertices, more than the " + std::to_string(body.size()) +
                               " bytes of data can hold");
  }

  Soup soup;
  soup.format = "ply " + format;
  SoupPart& part = soup.parts.emplace_back();
  part.name = "ply";
  part.V.resize(vertex->count, 3);
  TextScanner text(body, path, /*hash_comments=*/false);
  BinaryReader bin(body, format == "binary_big_endian", path);
  const int64_t header_lines = h.line() + 1;
  // a file without faces is a point cloud, where NaN marks a missing point
  const bool cloud = !face || face->count == 0;

  // one value of the body, as text or binary
  auto value = [&](Type t, const std::string& where) -> double {
    if (!ascii) {
      return bin.read(t, where);
    }
    const std::string_view token = text.next_token();
    double v = 0;
    if (token.empty()) {
      throw InputError(path, "file ends inside " + where + " (truncated)");
    }
    if (!parse_double(token, v)) {
      throw InputError(path, "line " + std::to_string(text.line() + header_lines - 1) + ": in " +
                                 where + ": expected a number, found '" +
                                 std::string(token.substr(0, 40)) + "'");
    }
    return v;
  };

  // the body, element by element in header order
  int64_t file_face = 0;
  for (const Element& e : elements) {
    for (int64_t r = 0; r < e.count; ++r) {
      const std::string where = e.name + " " + std::to_string(r);
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (!p.is_list) {
          const double v = value(p.type, where);
          if (&e == vertex) {
            for (int axis = 0; axis < 3; ++axis) {
              if (xyz[axis] == static_cast<int>(k)) {
                if (!std::isfinite(v) && !(cloud && std::isnan(v))) {
                  throw InputError(path, where + " has a non-finite coordinate");
                }
                part.V(r, axis) = v;
              }
            }
          }
          continue;
        }
        const double n = value(p.count_type, where);
        if (n < 0 || n > (1 << 20)) {
          throw InputError(path, where + ": list length " + std::to_string(n) + " is invalid");
        }
        const bool is_faces = &e == face && static_cast<int>(k) == face_list;
        if (is_faces && n < 3) {
          throw InputError(path, where + " has " + std::to_string(static_cast<int64_t>(n)) +
                                     " vertices; a face needs at least 3");
        }
        for (int64_t q = 0; q < static_cast<int64_t>(n); ++q) {
          const double i = value(p.type, where);
          if (is_faces) {
            if (!(i >= 0 && i < static_cast<double>(vertex->count)) || i != std::floor(i)) {
              throw InputError(path, where + " refers to vertex " + std::to_string(i) +
                                         ", but there are " + std::to_string(vertex->count) +
                                         " vertices");
            }
            part.poly_indices.push_back(static_cast<int32_t>(i));
          }
        }
        if (is_faces) {
          part.poly_offsets.push_back(static_cast<int64_t>(part.poly_indices.size()));
          part.file_face.push_back(file_face++);
        }
      }
    }
  }
  // no faces: a point cloud, organized when the header gives the grid
  if (part.num_faces() == 0) {
    soup.is_cloud = true;
    if (num_cols > 0 && num_rows > 0 && num_cols * num_rows == vertex->count) {
      soup.cloud_width = num_cols;
      soup.cloud_height = num_rows;
    } else {
      soup.cloud_width = vertex->count;
      soup.cloud_height = 1;
    }
  }
  return soup;
}

}  // namespace plinth
