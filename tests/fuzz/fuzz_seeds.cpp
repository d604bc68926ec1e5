// SPDX-License-Identifier: GPL-3.0-or-later
// plinth_fuzz_seeds DIR: the fuzzers' seed corpus, written to DIR/<target>/, from the generated
// models (each in every format the loaders read), the malformed corpus of tests/data/bad, small
// organized point clouds, the example sweep spec and real cache entries.
#include <Eigen/Core>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/cache_entry.h"
#include "engine/cluster_cache.h"
#include "engine/file_bytes.h"
#include "engine/model.h"
#include "engine/reach_map_file.h"
#include "kernels/face_adjacency.h"

namespace fs = std::filesystem;
using namespace plinth;

namespace {

// the model seeds' first byte: the extension load_model_input gives the rest
enum Format : char { kOff = 0, kPly = 1, kObj = 2, kStl = 3 };

void put(const fs::path& path, const std::string& bytes) {
  write_file_atomically(path.string(), bytes);
}

// a file's bytes, empty ones too
std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in) {
    throw std::runtime_error("cannot read " + path.string());
  }
  return s.str();
}

template <typename T>
void append(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// a mesh as OFF text
std::string off_text(const Mesh& m) {
  std::ostringstream s;
  s << "OFF\n" << m.V.rows() << ' ' << m.F.rows() << " 0\n";
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    s << m.V(v, 0) << ' ' << m.V(v, 1) << ' ' << m.V(v, 2) << '\n';
  }
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    s << "3 " << m.F(f, 0) << ' ' << m.F(f, 1) << ' ' << m.F(f, 2) << '\n';
  }
  return s.str();
}

// a mesh as PLY, ascii or binary little endian
std::string ply_bytes(const Mesh& m, bool binary) {
  std::ostringstream h;
  h << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
    << "comment a plinth fuzz seed\nelement vertex " << m.V.rows()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.F.rows()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string s = h.str();
  std::ostringstream body;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    for (int k = 0; k < 3; ++k) {
      if (binary) {
        append(s, float(m.V(v, k)));
      } else {
        body << float(m.V(v, k)) << (k < 2 ? ' ' : '\n');
      }
    }
  }
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    if (binary) {
      append(s, uint8_t(3));
      for (int k = 0; k < 3; ++k) {
        append(s, int32_t(m.F(f, k)));
      }
    } else {
      body << "3 " << m.F(f, 0) << ' ' << m.F(f, 1) << ' ' << m.F(f, 2) << '\n';
    }
  }
  return s + body.str();
}

// a mesh as OBJ text
std::string obj_text(const Mesh& m) {
  std::ostringstream s;
  s << "# a plinth fuzz seed\no seed\n";
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    s << "v " << m.V(v, 0) << ' ' << m.V(v, 1) << ' ' << m.V(v, 2) << '\n';
  }
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    s << "f " << m.F(f, 0) + 1 << ' ' << m.F(f, 1) + 1 << ' ' << m.F(f, 2) + 1 << '\n';
  }
  return s.str();
}

// a mesh as STL, ascii or binary
std::string stl_bytes(const Mesh& m, bool binary) {
  std::ostringstream text;
  std::string bin(80, ' ');
  append(bin, uint32_t(m.F.rows()));
  text << "solid seed\n";
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    text << "facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\nouter loop\n";
    for (int k = 0; k < 3; ++k) {
      append(bin, float(n[k]));
    }
    for (const Eigen::Vector3d* p : {&a, &b, &c}) {
      text << "vertex " << p->x() << ' ' << p->y() << ' ' << p->z() << '\n';
      for (int k = 0; k < 3; ++k) {
        append(bin, float((*p)[k]));
      }
    }
    text << "endloop\nendfacet\n";
    append(bin, uint16_t(0));
  }
  text << "endsolid seed\n";
  return binary ? bin : text.str();
}

// an organized cloud of w x h points: a table top seen from above with a box on it and a
// few points missing, as PCD ascii, binary or binary_compressed (LZF literal runs)
std::string pcd_bytes(int w, int h, const std::string& data) {
  std::vector<float> xyz;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const float x = float(c - w / 2) * 0.02f, y = float(r - h / 2) * 0.02f;
      const bool box = std::abs(c - w / 2) < w / 6 && std::abs(r - h / 2) < h / 6;
      const float z = (r * w + c) % 29 == 7 ? std::nanf("") : (box ? 0.9f : 1.0f);
      xyz.insert(xyz.end(), {x, y, z});
    }
  }
  std::ostringstream s;
  s << "# .PCD v0.7 - a plinth fuzz seed\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
    << "COUNT 1 1 1\nWIDTH " << w << "\nHEIGHT " << h << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
    << w * h << "\nDATA " << data << '\n';
  std::string out = s.str();
  const size_t n = size_t(w) * size_t(h);
  if (data == "ascii") {
    std::ostringstream body;
    for (size_t i = 0; i < n; ++i) {
      body << xyz[3 * i] << ' ' << xyz[3 * i + 1] << ' ' << xyz[3 * i + 2] << '\n';
    }
    return out + body.str();
  }
  std::string raw;
  if (data == "binary") {
    raw.assign(reinterpret_cast<const char*>(xyz.data()), xyz.size() * 4);
    return out + raw;
  }
  // binary_compressed: fields one after another, then LZF literal runs of up to 32 bytes
  for (int k = 0; k < 3; ++k) {
    for (size_t i = 0; i < n; ++i) {
      append(raw, xyz[3 * i + size_t(k)]);
    }
  }
  std::string lzf;
  for (size_t at = 0; at < raw.size(); at += 32) {
    const size_t run = std::min<size_t>(32, raw.size() - at);
    lzf.push_back(char(run - 1));
    lzf.append(raw, at, run);
  }
  append(out, uint32_t(lzf.size()));
  append(out, uint32_t(raw.size()));
  return out + lzf;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: plinth_fuzz_seeds DIR\n");
    return 2;
  }
  const fs::path out = argv[1];
  for (const char* target : {"load_model", "read_pcd", "sweep_spec", "cache_entry"}) {
    fs::create_directories(out / target);
  }
  try {
    // every generated model in every format the loaders read
    int count = 0;
    for (const char* spec : {"gen:cube", "gen:box", "gen:l_shape", "gen:open_tray",
                             "gen:cylinder:segments=8", "gen:table", "gen:mug:segments=8"}) {
      const Mesh mesh = load_model(spec).mesh;
      const std::string stem = std::string(spec).substr(4, std::string(spec).find(':', 4) - 4);
      const fs::path dir = out / "load_model";
      put(dir / (stem + ".off"), char(kOff) + off_text(mesh));
      put(dir / (stem + ".ply"), char(kPly) + ply_bytes(mesh, false));
      put(dir / (stem + ".bin.ply"), char(kPly) + ply_bytes(mesh, true));
      put(dir / (stem + ".obj"), char(kObj) + obj_text(mesh));
      put(dir / (stem + ".stl"), char(kStl) + stl_bytes(mesh, false));
      put(dir / (stem + ".bin.stl"), char(kStl) + stl_bytes(mesh, true));
      count += 6;
    }
    // the malformed corpus, each file under its own loader
    for (const fs::directory_entry& e : fs::directory_iterator(PLINTH_TEST_DATA "/bad")) {
      const std::string ext = lower_extension(e.path().string());
      const std::string bytes = bytes_of(e.path());
      const fs::path name = "bad-" + e.path().filename().string();
      if (ext == "pcd") {
        put(out / "read_pcd" / name, bytes);
      } else if (ext == "off" || ext == "ply" || ext == "obj" || ext == "stl") {
        const char format = ext == "off" ? kOff : ext == "ply" ? kPly : ext == "obj" ? kObj : kStl;
        put(out / "load_model" / name, format + bytes);
      } else {
        continue;
      }
      ++count;
    }
    // organized clouds in each encoding
    for (const char* data : {"ascii", "binary", "binary_compressed"}) {
      put(out / "read_pcd" / (std::string("table-") + data + ".pcd"), pcd_bytes(12, 9, data));
      ++count;
    }
    // the example spec, and one of generated models alone
    put(out / "sweep_spec" / "example.yaml", bytes_of(PLINTH_SWEEPS "/example.yaml"));
    put(out / "sweep_spec" / "small.yaml",
        "objects: [gen:cube, {path: gen:box, scale: 0.5}]\n"
        "environments: [gen:table]\n"
        "clicks: {random: 8, seed: 3}\n"
        "placement: {yaw_steps: 2, clearance: true, time_limit: 1}\n"
        "batch: 4\n");
    count += 2;
    // the table's planar clusters entry, as its payload (mode 0) and as its file (mode 1)
    const fs::path scratch = fs::temp_directory_path() / "plinth-fuzz-seeds";
    fs::remove_all(scratch);
    const Mesh table = load_model("gen:table").mesh;
    CacheResult result;
    FaceAdjacency adjacency;
    cached_planar_clusters(table, {}, scratch, result, adjacency);
    const fs::path entry =
        cache_entry_path(scratch, kPlanarClustersEntry, planar_clusters_key(table, {}));
    bool corrupt = false;
    const std::optional<std::string> payload =
        read_cache_entry(entry, kPlanarClustersEntry, std::nullopt, corrupt);
    if (!payload) {
      throw std::runtime_error("the table's cache entry was not written");
    }
    put(out / "cache_entry" / "clusters-payload", char(0) + *payload);
    put(out / "cache_entry" / "clusters-file", char(1) + bytes_of(entry));
    // a small reachability map, as its payload (mode 2) and as its file (mode 3)
    ReachMap map;
    map.voxel = 0.1;
    map.cells = 2;
    map.direction_cells = 1;
    map.rolls = 1;
    map.bits.assign((map.bins() + 63) / 64, 0x5555555555555555ull);
    const ReachMapSource source{PLINTH_ROBOTS "/ur5.urdf", "base_link", "tool0", {}};
    write_reach_map(scratch / "map.prm", map, source);
    const std::optional<std::string> map_payload =
        read_cache_entry(scratch / "map.prm", kReachMapEntry, std::nullopt, corrupt);
    put(out / "cache_entry" / "map-payload", char(2) + map_payload.value());
    put(out / "cache_entry" / "map-file", char(3) + bytes_of(scratch / "map.prm"));
    count += 4;
    fs::remove_all(scratch);
    std::printf("plinth_fuzz_seeds: %d seeds in %s\n", count, out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plinth_fuzz_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
