// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/cluster_cache.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace plinth {
namespace {

constexpr char kMagic[8] = {'P', 'L', 'N', 'T', 'C', 'L', 'U', '1'};

// 64-bit FNV-1a
struct Fnv {
  uint64_t h = 1469598103934665603ull;
  void add(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h = (h ^ p[i]) * 1099511628211ull;
    }
  }
  template <typename T>
  void add(const T& v) {
    add(&v, sizeof v);
  }
};

// the entry's layout: magic, version, key, faces, clusters, ids, checksum of all before it
struct Header {
  char magic[8];
  uint32_t version;
  uint32_t clusters;
  uint64_t key;
  uint64_t faces;
};

std::filesystem::path entry_path(const std::filesystem::path& dir, uint64_t key) {
  char name[32];
  std::snprintf(name, sizeof name, "%016llx.plc", static_cast<unsigned long long>(key));
  return dir / name;
}

// read an entry; nullopt when absent; `corrupt` when present but unusable
std::optional<PlanarClusters> read_entry(const std::filesystem::path& path, uint64_t key,
                                         int64_t faces, bool& corrupt) {
  corrupt = false;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return std::nullopt;
  }
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  corrupt = true;
  const size_t want = sizeof(Header) + size_t(faces) * 4 + 8;
  if (bytes.size() != want) {
    return std::nullopt;
  }
  Header h;
  std::memcpy(&h, bytes.data(), sizeof h);
  if (std::memcmp(h.magic, kMagic, 8) != 0 || h.version != kPlanarClustersVersion || h.key != key ||
      h.faces != uint64_t(faces)) {
    return std::nullopt;
  }
  Fnv sum;
  sum.add(bytes.data(), want - 8);
  uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + want - 8, 8);
  if (stored != sum.h) {
    return std::nullopt;
  }
  PlanarClusters pc;
  pc.num_clusters = int32_t(h.clusters);
  pc.face_cluster.resize(size_t(faces));
  std::memcpy(pc.face_cluster.data(), bytes.data() + sizeof h, size_t(faces) * 4);
  for (int32_t id : pc.face_cluster) {
    if (id < 0 || id >= pc.num_clusters) {
      return std::nullopt;
    }
  }
  corrupt = false;
  return pc;
}

// write an entry through a temporary and a rename; false when the folder is not writable
bool write_entry(const std::filesystem::path& path, uint64_t key, const PlanarClusters& pc) {
  Header h;
  std::memcpy(h.magic, kMagic, 8);
  h.version = kPlanarClustersVersion;
  h.clusters = uint32_t(pc.num_clusters);
  h.key = key;
  h.faces = pc.face_cluster.size();
  std::string bytes(reinterpret_cast<const char*>(&h), sizeof h);
  bytes.append(reinterpret_cast<const char*>(pc.face_cluster.data()), pc.face_cluster.size() * 4);
  Fnv sum;
  sum.add(bytes.data(), bytes.size());
  bytes.append(reinterpret_cast<const char*>(&sum.h), 8);

  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  // a temporary of this process's own: concurrent writers of one key never mix their bytes
  const std::filesystem::path tmp = path.string() + "." + std::to_string(::getpid()) + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    if (!out) {
      std::filesystem::remove(tmp, ec);
      return false;
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return false;
  }
  return true;
}

}  // namespace

const char* cache_result_name(CacheResult r) {
  switch (r) {
    case CacheResult::kNone:
      return "none";
    case CacheResult::kHit:
      return "hit";
    case CacheResult::kStored:
      return "stored";
    case CacheResult::kReplaced:
      return "replaced";
  }
  return "none";
}

uint64_t planar_clusters_key(const Mesh& mesh, const PlanarClusterOptions& options) {
  Fnv f;
  f.add(kPlanarClustersVersion);
  const int64_t nv = mesh.V.rows(), nf = mesh.F.rows();
  f.add(nv);
  f.add(nf);
  f.add(mesh.V.data(), size_t(nv) * 3 * sizeof(double));
  f.add(mesh.F.data(), size_t(nf) * 3 * sizeof(int32_t));
  f.add(options.thickness);
  f.add(options.max_angle);
  return f.h;
}

PlanarClusters cached_planar_clusters(const Mesh& mesh, const FaceAdjacency& adjacency,
                                      const PlanarClusterOptions& options,
                                      const std::filesystem::path& dir, CacheResult& result) {
  result = CacheResult::kNone;
  const auto compute = [&] { return planar_clusters(mesh.V, mesh.F, adjacency, options); };
  if (dir.empty()) {
    return compute();
  }

  // an intact entry answers; a damaged one is replaced
  const uint64_t key = planar_clusters_key(mesh, options);
  const std::filesystem::path path = entry_path(dir, key);
  bool corrupt = false;
  if (auto cached = read_entry(path, key, mesh.F.rows(), corrupt)) {
    result = CacheResult::kHit;
    return *cached;
  }
  PlanarClusters pc = compute();
  if (write_entry(path, key, pc)) {
    result = corrupt ? CacheResult::kReplaced : CacheResult::kStored;
  }
  return pc;
}

}  // namespace plinth
