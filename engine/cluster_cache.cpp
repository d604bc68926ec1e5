// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/cluster_cache.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace plinth {
namespace {

// one kind of per-face labelling on disk: its magic, version and file extension
struct EntryKind {
  char magic[8];
  uint32_t version;
  const char* extension;
};
constexpr EntryKind kClusterEntry = {
    {'P', 'L', 'N', 'T', 'C', 'L', 'U', '1'}, kPlanarClustersVersion, "plc"};
constexpr EntryKind kPieceEntry = {
    {'P', 'L', 'N', 'T', 'C', 'V', 'X', '1'}, kConvexDecompositionVersion, "pld"};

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

// the hash of a mesh's positions and indices and a version
Fnv mesh_hash(const Mesh& mesh, uint32_t version) {
  Fnv f;
  f.add(version);
  const int64_t nv = mesh.V.rows(), nf = mesh.F.rows();
  f.add(nv);
  f.add(nf);
  f.add(mesh.V.data(), size_t(nv) * 3 * sizeof(double));
  f.add(mesh.F.data(), size_t(nf) * 3 * sizeof(int32_t));
  return f;
}

// a per-face labelling: label of each face in [0, count)
struct FaceLabels {
  std::vector<int32_t> label;
  int32_t count = 0;
};

// the entry's layout: magic, version, key, faces, labels, ids, checksum of all before it
struct Header {
  char magic[8];
  uint32_t version;
  uint32_t labels;
  uint64_t key;
  uint64_t faces;
};

std::filesystem::path entry_path(const std::filesystem::path& dir, const EntryKind& kind,
                                 uint64_t key) {
  char name[40];
  std::snprintf(name, sizeof name, "%016llx.%s", static_cast<unsigned long long>(key),
                kind.extension);
  return dir / name;
}

// read an entry; nullopt when absent; `corrupt` when present but unusable
std::optional<FaceLabels> read_entry(const std::filesystem::path& path, const EntryKind& kind,
                                     uint64_t key, int64_t faces, bool& corrupt) {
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
  if (std::memcmp(h.magic, kind.magic, 8) != 0 || h.version != kind.version || h.key != key ||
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
  FaceLabels labels;
  labels.count = int32_t(h.labels);
  labels.label.resize(size_t(faces));
  std::memcpy(labels.label.data(), bytes.data() + sizeof h, size_t(faces) * 4);
  for (int32_t id : labels.label) {
    if (id < 0 || id >= labels.count) {
      return std::nullopt;
    }
  }
  corrupt = false;
  return labels;
}

// write an entry through a temporary and a rename; false when the folder is not writable
bool write_entry(const std::filesystem::path& path, const EntryKind& kind, uint64_t key,
                 const FaceLabels& labels) {
  Header h;
  std::memcpy(h.magic, kind.magic, 8);
  h.version = kind.version;
  h.labels = uint32_t(labels.count);
  h.key = key;
  h.faces = labels.label.size();
  std::string bytes(reinterpret_cast<const char*>(&h), sizeof h);
  bytes.append(reinterpret_cast<const char*>(labels.label.data()), labels.label.size() * 4);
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

// the labelling under `key` from `dir` when intact there, else compute() stored there
template <typename Compute>
FaceLabels cached_labels(const EntryKind& kind, uint64_t key, int64_t faces,
                         const std::filesystem::path& dir, CacheResult& result, Compute&& compute) {
  result = CacheResult::kNone;
  if (dir.empty()) {
    return compute();
  }
  // an intact entry answers; a damaged one is replaced
  const std::filesystem::path path = entry_path(dir, kind, key);
  bool corrupt = false;
  if (auto cached = read_entry(path, kind, key, faces, corrupt)) {
    result = CacheResult::kHit;
    return *cached;
  }
  FaceLabels labels = compute();
  if (write_entry(path, kind, key, labels)) {
    result = corrupt ? CacheResult::kReplaced : CacheResult::kStored;
  }
  return labels;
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
  Fnv f = mesh_hash(mesh, kPlanarClustersVersion);
  f.add(options.thickness);
  f.add(options.max_angle);
  return f.h;
}

PlanarClusters cached_planar_clusters(const Mesh& mesh, const FaceAdjacency& adjacency,
                                      const PlanarClusterOptions& options,
                                      const std::filesystem::path& dir, CacheResult& result) {
  FaceLabels labels = cached_labels(
      kClusterEntry, planar_clusters_key(mesh, options), mesh.F.rows(), dir, result, [&] {
        PlanarClusters pc = planar_clusters(mesh.V, mesh.F, adjacency, options);
        return FaceLabels{std::move(pc.face_cluster), pc.num_clusters};
      });
  PlanarClusters pc;
  pc.face_cluster = std::move(labels.label);
  pc.num_clusters = labels.count;
  return pc;
}

uint64_t convex_decomposition_key(const Mesh& mesh, const ConvexDecompositionOptions& options) {
  Fnv f = mesh_hash(mesh, kConvexDecompositionVersion);
  f.add(options.concavity);
  f.add(options.convex_tolerance);
  f.add(options.max_faces);
  return f.h;
}

ConvexDecomposition cached_convex_decomposition(const Mesh& mesh, const FaceComponents& components,
                                                const ConvexDecompositionOptions& options,
                                                const std::filesystem::path& dir,
                                                CacheResult& result) {
  FaceLabels labels = cached_labels(
      kPieceEntry, convex_decomposition_key(mesh, options), mesh.F.rows(), dir, result, [&] {
        ConvexDecomposition d = convex_decomposition(mesh.V, mesh.F, components, options);
        return FaceLabels{std::move(d.face_piece), d.num_pieces};
      });
  ConvexDecomposition d;
  d.face_piece = std::move(labels.label);
  d.num_pieces = labels.count;
  return d;
}

}  // namespace plinth
