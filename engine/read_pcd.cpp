// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/read_pcd.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "engine/error.h"
#include "engine/text_scanner.h"
#include "kernels/lzf_decompress.h"

namespace plinth {
namespace {

struct Field {
  std::string name;
  int64_t size = 4;
  char type = 'F';
  int64_t count = 1;
  int64_t offset = 0;  // byte offset within one point (binary layout)
};

double decode_value(const unsigned char* p, const Field& f) {
  if (f.type == 'F' && f.size == 4) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  double v;
  std::memcpy(&v, p, 8);
  return v;
}

}  // namespace

Soup read_pcd(std::string_view bytes, const std::string& path) {
  TextScanner h(bytes, path, /*hash_comments=*/true);
  std::vector<Field> fields;
  int64_t width = -1;
  int64_t height = -1;
  int64_t points = -1;
  double viewpoint[7] = {0, 0, 0, 1, 0, 0, 0};
  std::string data;

  // header: keyword lines up to DATA
  if (!h.skip_blank_lines()) {
    throw InputError(path, "no content (only blank lines or comments)");
  }
  bool first = true;
  while (data.empty()) {
    if (!h.skip_blank_lines()) {
      throw InputError(path, "PCD header ends without a DATA line (truncated or not PCD)");
    }
    const std::string key(h.next_token());
    if (first && key != "VERSION" && key != "FIELDS") {
      h.fail("not a PCD file: expected a 'VERSION' or 'FIELDS' line, found '" + key.substr(0, 40) +
             "'");
    }
    first = false;
    auto per_field = [&](auto&& set) {
      size_t k = 0;
      for (std::string_view t = h.next_token_on_line(); !t.empty(); t = h.next_token_on_line()) {
        if (k >= fields.size()) {
          h.fail(key + " lists more entries than FIELDS has fields");
        }
        set(fields[k++], t);
      }
      if (k != fields.size()) {
        h.fail(key + " lists " + std::to_string(k) + " entries for " +
               std::to_string(fields.size()) + " fields");
      }
    };
    if (key == "VERSION") {
      h.next_token_on_line();
    } else if (key == "FIELDS" || key == "COLUMNS") {
      for (std::string_view t = h.next_token_on_line(); !t.empty(); t = h.next_token_on_line()) {
        fields.push_back(Field{std::string(t)});
      }
    } else if (key == "SIZE") {
      per_field([&](Field& f, std::string_view t) {
        int64_t v = 0;
        if (!parse_int(t, v) || (v != 1 && v != 2 && v != 4 && v != 8)) {
          h.fail("SIZE of field '" + f.name + "' is '" + std::string(t) + "', not 1, 2, 4 or 8");
        }
        f.size = v;
      });
    } else if (key == "TYPE") {
      per_field([&](Field& f, std::string_view t) {
        if (t != "F" && t != "I" && t != "U") {
          h.fail("TYPE of field '" + f.name + "' is '" + std::string(t) + "', not F, I or U");
        }
        f.type = t[0];
      });
    } else if (key == "COUNT") {
      per_field([&](Field& f, std::string_view t) {
        int64_t v = 0;
        if (!parse_int(t, v) || v < 1 || v > 1 << 20) {
          h.fail("COUNT of field '" + f.name + "' is '" + std::string(t) + "'");
        }
        f.count = v;
      });
    } else if (key == "WIDTH") {
      width = h.next_int_on_line("WIDTH", 0, INT32_MAX);
    } else if (key == "HEIGHT") {
      height = h.next_int_on_line("HEIGHT", 0, INT32_MAX);
    } else if (key == "POINTS") {
      points = h.next_int_on_line("POINTS", 0, INT32_MAX);
    } else if (key == "VIEWPOINT") {
      for (double& v : viewpoint) {
        v = h.next_double_on_line("a VIEWPOINT value");
      }
    } else if (key == "DATA") {
      data = std::string(h.next_token_on_line());
      if (data != "ascii" && data != "binary" && data != "binary_compressed") {
        h.fail("DATA is '" + data + "', not ascii, binary or binary_compressed");
      }
    } else {
      h.fail("unknown PCD header line '" + key.substr(0, 40) + "'");
    }
    h.skip_line();
  }

  // the header must be complete and agree with itself
  if (fields.empty()) {
    throw InputError(path, "PCD header has no FIELDS line");
  }
  if (width < 0 || height < 0) {
    throw InputError(path, "PCD header lacks WIDTH or HEIGHT");
  }
  if (points < 0) {
    points = width * height;
  }
  if (points != width * height) {
    throw InputError(path, "PCD header says POINTS " + std::to_string(points) +
                               " but WIDTH x HEIGHT is " + std::to_string(width) + " x " +
                               std::to_string(height) + " = " + std::to_string(width * height));
  }
  if (points == 0) {
    throw InputError(path, "PCD has no points");
  }
  int xyz[3] = {-1, -1, -1};
  int64_t point_size = 0;
  for (size_t k = 0; k < fields.size(); ++k) {
    Field& f = fields[k];
    f.offset = point_size;
    point_size += f.size * f.count;
    const int axis = f.name == "x" ? 0 : f.name == "y" ? 1 : f.name == "z" ? 2 : -1;
    if (axis >= 0) {
      if (f.type != 'F' || (f.size != 4 && f.size != 8) || f.count != 1) {
        throw InputError(path, "PCD field '" + f.name + "' must be one float (F 4 or F 8)");
      }
      xyz[axis] = static_cast<int>(k);
    }
  }
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) {
    throw InputError(path, "PCD has no x, y and z fields");
  }

  Soup soup;
  soup.format = "pcd " + data;
  soup.is_cloud = true;
  soup.cloud_width = width;
  soup.cloud_height = height;
  soup.p_sensor = Eigen::Vector3d(viewpoint[0], viewpoint[1], viewpoint[2]);
  SoupPart& part = soup.parts.emplace_back();
  part.name = "pcd";
  const size_t body_start = h.offset();
  const std::string_view body = bytes.substr(body_start);

  // check the data size before allocating what the header asks for
  const int64_t raw_size = points * point_size;
  if (data == "binary" && static_cast<int64_t>(body.size()) < raw_size) {
    throw InputError(path, "binary data holds " + std::to_string(body.size()) + " bytes, but " +
                               std::to_string(points) + " points of " + std::to_string(point_size) +
                               " bytes need " + std::to_string(raw_size) +
                               " (truncated, or the header lies)");
  }
  if (data == "ascii" && static_cast<int64_t>(body.size()) < points * 2 * 3) {
    throw InputError(path, "ascii data holds " + std::to_string(body.size()) +
                               " bytes, too few for " + std::to_string(points) +
                               " points (truncated, or the header lies)");
  }
  part.V.resize(points, 3);

  if (data == "ascii") {
    // one point per line, fields in order
    TextScanner t(body, path, /*hash_comments=*/false);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int64_t i = 0; i < points; ++i) {
      for (size_t k = 0; k < fields.size(); ++k) {
        for (int64_t c = 0; c < fields[k].count; ++c) {
          const std::string_view token = t.next_token();
          if (token.empty()) {
            throw InputError(path, "ascii data ends at point " + std::to_string(i) + " of " +
                                       std::to_string(points) + " (truncated)");
          }
          double v = 0;
          if (!parse_double(token, v)) {
            throw InputError(path, "ascii data, point " + std::to_string(i) + ": '" +
                                       std::string(token.substr(0, 40)) + "' is not a number");
          }
          for (int axis = 0; axis < 3; ++axis) {
            if (xyz[axis] == static_cast<int>(k)) {
              part.V(i, axis) = std::isfinite(v) ? v : nan;
            }
          }
        }
      }
    }
  } else if (data == "binary") {
    // array of structures: each point's fields together
    const auto* base = reinterpret_cast<const unsigned char*>(body.data());
    for (int64_t i = 0; i < points; ++i) {
      for (int axis = 0; axis < 3; ++axis) {
        const Field& f = fields[size_t(xyz[axis])];
        part.V(i, axis) = decode_value(base + i * point_size + f.offset, f);
      }
    }
  } else {
    // binary_compressed: two sizes, then LZF data decoding to a structure of arrays
    if (body.size() < 8) {
      throw InputError(path, "binary_compressed data is " + std::to_string(body.size()) +
                                 " bytes, too short for its two size words");
    }
    uint32_t compressed = 0;
    uint32_t uncompressed = 0;
    std::memcpy(&compressed, body.data(), 4);
    std::memcpy(&uncompressed, body.data() + 4, 4);
    if (static_cast<int64_t>(uncompressed) != raw_size) {
      throw InputError(path,
                       "binary_compressed data says it unpacks to " + std::to_string(uncompressed) +
                           " bytes, but " + std::to_string(points) + " points of " +
                           std::to_string(point_size) + " bytes need " + std::to_string(raw_size));
    }
    if (compressed > body.size() - 8) {
      throw InputError(path, "binary_compressed data says it holds " + std::to_string(compressed) +
                                 " bytes, but only " + std::to_string(body.size() - 8) +
                                 " follow (truncated)");
    }
    std::vector<uint8_t> raw(static_cast<size_t>(raw_size));
    const int64_t got =
        lzf_decompress({reinterpret_cast<const uint8_t*>(body.data()) + 8, compressed}, raw);
    if (got != raw_size) {
      throw InputError(path, "binary_compressed data is corrupt (LZF stream " +
                                 std::string(got < 0 ? "malformed" : "too short") + ")");
    }
    // field k's values for all points lie together, at points * (sum of earlier field sizes)
    for (int axis = 0; axis < 3; ++axis) {
      const Field& f = fields[size_t(xyz[axis])];
      const unsigned char* column = raw.data() + points * f.offset;
      for (int64_t i = 0; i < points; ++i) {
        part.V(i, axis) = decode_value(column + i * f.size, f);
      }
    }
  }

  // infinite coordinates are missing points too
  for (int64_t i = 0; i < points; ++i) {
    if (!part.V.row(i).allFinite()) {
      part.V.row(i).setConstant(std::numeric_limits<double>::quiet_NaN());
    }
  }
  return soup;
}

}  // namespace plinth
