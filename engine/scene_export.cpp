// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/scene_export.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "engine/error.h"
#include "engine/file_bytes.h"

namespace plinth {
namespace {

// append the bytes of a trivially copyable value (the machine is little-endian, as both formats
// want)
template <typename T>
void put(std::string& out, const T& value) {
  static_assert(std::endian::native == std::endian::little);
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

// binary PLY: every mesh merged, the environment grey and the copies orange
std::string ply_bytes(const Mesh& env, const Mesh& object,
                      const std::vector<Eigen::Isometry3d>& X_WO) {
  const int64_t nv = env.V.rows() + int64_t(X_WO.size()) * object.V.rows();
  const int64_t nf = env.F.rows() + int64_t(X_WO.size()) * object.F.rows();
  std::string out =
      "ply\nformat binary_little_endian 1.0\ncomment written by plinth\nelement vertex " +
      std::to_string(nv) +
      "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty "
      "uchar green\nproperty uchar blue\nelement face " +
      std::to_string(nf) + "\nproperty list uchar int vertex_indices\nend_header\n";
  // vertices
  auto vertex = [&](const Eigen::Vector3d& p, const uint8_t(&rgb)[3]) {
    for (int k = 0; k < 3; ++k) {
      put(out, float(p[k]));
    }
    out.append(reinterpret_cast<const char*>(rgb), 3);
  };
  static const uint8_t grey[3] = {170, 170, 170}, orange[3] = {235, 120, 30};
  for (Eigen::Index v = 0; v < env.V.rows(); ++v) {
    vertex(env.V.row(v).transpose(), grey);
  }
  for (const Eigen::Isometry3d& X : X_WO) {
    for (Eigen::Index v = 0; v < object.V.rows(); ++v) {
      vertex(X * object.V.row(v).transpose(), orange);
    }
  }
  // faces, each copy's indices shifted past the vertices before it
  auto faces = [&](const MatX3i& F, int32_t base) {
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      put(out, uint8_t(3));
      for (int k = 0; k < 3; ++k) {
        put(out, int32_t(F(f, k) + base));
      }
    }
  };
  faces(env.F, 0);
  for (size_t c = 0; c < X_WO.size(); ++c) {
    faces(object.F, int32_t(env.V.rows() + int64_t(c) * object.V.rows()));
  }
  return out;
}

// binary glTF: two meshes (environment, object), a node per object copy, under a root node that
// turns z-up into y-up
std::string glb_bytes(const Mesh& env, const Mesh& object,
                      const std::vector<Eigen::Isometry3d>& X_WO) {
  using nlohmann::json;
  std::string bin;
  json accessors = json::array(), views = json::array(), meshes = json::array();

  // one mesh: positions and indices in the binary chunk, 4-byte aligned
  auto add_mesh = [&](const Mesh& m, const std::string& name, int material) {
    const size_t pos_offset = bin.size();
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    Eigen::Vector3f hi = -lo;
    for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
      const Eigen::Vector3f p = m.V.row(v).transpose().cast<float>();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      for (int k = 0; k < 3; ++k) {
        put(bin, p[k]);
      }
    }
    const size_t idx_offset = bin.size();
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
      for (int k = 0; k < 3; ++k) {
        put(bin, uint32_t(m.F(f, k)));
      }
    }
    const int view = int(views.size());
    views.push_back({{"buffer", 0},
                     {"byteOffset", pos_offset},
                     {"byteLength", idx_offset - pos_offset},
                     {"target", 34962}});
    views.push_back({{"buffer", 0},
                     {"byteOffset", idx_offset},
                     {"byteLength", bin.size() - idx_offset},
                     {"target", 34963}});
    const int accessor = int(accessors.size());
    accessors.push_back({{"bufferView", view},
                         {"componentType", 5126},
                         {"count", m.V.rows()},
                         {"type", "VEC3"},
                         {"min", {lo.x(), lo.y(), lo.z()}},
                         {"max", {hi.x(), hi.y(), hi.z()}}});
    accessors.push_back({{"bufferView", view + 1},
                         {"componentType", 5125},
                         {"count", 3 * m.F.rows()},
                         {"type", "SCALAR"}});
    meshes.push_back({{"name", name},
                      {"primitives",
                       {{{"attributes", {{"POSITION", accessor}}},
                         {"indices", accessor + 1},
                         {"material", material}}}}});
  };
  add_mesh(env, "environment", 0);
  add_mesh(object, "object", 1);

  // nodes: the root (z-up to y-up: -90 degrees about x), the environment, the copies
  json nodes = json::array();
  json children = json::array();
  nodes.push_back({{"name", "plinth (z up)"},
                   {"rotation", {-std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)}},
                   {"children", json::array()}});
  nodes.push_back({{"name", "environment"}, {"mesh", 0}});
  children.push_back(1);
  for (size_t c = 0; c < X_WO.size(); ++c) {
    const Eigen::Quaterniond q(X_WO[c].linear());
    const Eigen::Vector3d t = X_WO[c].translation();
    children.push_back(int(nodes.size()));
    nodes.push_back({{"name", "placement " + std::to_string(c)},
                     {"mesh", 1},
                     {"rotation", {q.x(), q.y(), q.z(), q.w()}},
                     {"translation", {t.x(), t.y(), t.z()}}});
  }
  nodes[0]["children"] = children;
  const json gltf = {
      {"asset", {{"version", "2.0"}, {"generator", "plinth"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", nodes},
      {"meshes", meshes},
      {"materials",
       {{{"name", "environment"},
         {"doubleSided", true},
         {"pbrMetallicRoughness",
          {{"baseColorFactor", {0.67, 0.67, 0.67, 1.0}}, {"metallicFactor", 0.0}}}},
        {{"name", "object"},
         {"pbrMetallicRoughness",
          {{"baseColorFactor", {0.92, 0.47, 0.12, 1.0}}, {"metallicFactor", 0.0}}}}}},
      {"accessors", accessors},
      {"bufferViews", views},
      {"buffers", {{{"byteLength", bin.size()}}}}};

  // the container: header, JSON chunk padded with spaces, BIN chunk padded with zeros
  std::string text = gltf.dump();
  text.append((4 - text.size() % 4) % 4, ' ');
  bin.append((4 - bin.size() % 4) % 4, '\0');
  std::string out;
  put(out, uint32_t(0x46546C67));  // "glTF"
  put(out, uint32_t(2));
  put(out, uint32_t(12 + 8 + text.size() + 8 + bin.size()));
  put(out, uint32_t(text.size()));
  put(out, uint32_t(0x4E4F534A));  // "JSON"
  out += text;
  put(out, uint32_t(bin.size()));
  put(out, uint32_t(0x004E4942));  // "BIN"
  out += bin;
  return out;
}

}  // namespace

void check_export_format(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".glb" && ext != ".ply") {
    throw InputError(path, "cannot export to '" + ext + "': use .glb or .ply");
  }
}

void export_scene(const std::string& path, const Mesh& env, const Mesh& object,
                  const std::vector<Eigen::Isometry3d>& X_WO) {
  check_export_format(path);
  const bool glb = lower_extension(path) == ".glb";
  write_file_atomically(path, glb ? glb_bytes(env, object, X_WO) : ply_bytes(env, object, X_WO));
}

}  // namespace plinth
