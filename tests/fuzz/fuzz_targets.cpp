// SPDX-License-Identifier: GPL-3.0-or-later
#include "tests/fuzz/fuzz_targets.h"

#include <unistd.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "engine/cluster_cache.h"
#include "engine/clusters.h"
#include "engine/error.h"
#include "engine/file_bytes.h"
#include "engine/model.h"
#include "engine/placement.h"
#include "engine/reach_map_file.h"
#include "engine/sweep_spec_file.h"

namespace plinth::fuzz {
namespace {

namespace fs = std::filesystem;

// a folder of this process's own for the inputs, removed at exit
struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() / ("plinth-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

const fs::path& scratch() {
  static const Scratch s;
  return s.dir;
}

// `bytes` as the file `name` in the scratch folder (replacing what was there)
std::string write_input(const std::string& name, std::string_view bytes) {
  const std::string path = (scratch() / name).string();
  write_file_atomically(path, std::string(bytes));
  return path;
}

// the rule an InputError breaks, if any: it must name a file and say what is wrong
Violation check_input_error(const InputError& e, const std::string& file) {
  if (e.file() != file) {
    return "an InputError names '" + e.file() + "', not the file read, '" + file + "': " + e.what();
  }
  if (e.problem().empty()) {
    return "an InputError for " + file + " says nothing about the problem";
  }
  return std::nullopt;
}

// the rules a repaired mesh keeps: indices in range, finite positions, one source per face
Violation check_mesh(const Mesh& mesh) {
  const int64_t nv = mesh.V.rows(), nf = mesh.F.rows();
  if (!mesh.V.allFinite()) {
    return "a loaded mesh has a position that is not finite";
  }
  if (nf > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= nv)) {
    return "a loaded mesh has a vertex index out of range";
  }
  if (int64_t(mesh.face_source.size()) != nf || int64_t(mesh.face_part.size()) != nf) {
    return "a loaded mesh's face sources or parts do not match its faces";
  }
  for (int32_t part : mesh.face_part) {
    if (part < 0 || size_t(part) >= mesh.part_names.size()) {
      return "a loaded mesh's face names a part it does not have";
    }
  }
  return std::nullopt;
}

// the rules clusters keep: one cluster id in range per face
Violation check_clusters(const Mesh& mesh, const ClusteredModel& clusters) {
  if (int64_t(clusters.face_cluster.size()) != mesh.F.rows()) {
    return "the clusters do not label every face";
  }
  for (int32_t c : clusters.face_cluster) {
    if (c < 0 || size_t(c) >= clusters.clusters.size()) {
      return "a face's cluster id is out of range";
    }
  }
  return std::nullopt;
}

// load `path` and, when small, cluster it and prepare it for placement
Violation load_and_use(const std::string& path) {
  // meshes up to this size are clustered and prepared too (a few milliseconds at most)
  constexpr int64_t kClusterFaces = 4000, kPrepareFaces = 500;
  try {
    Model model = load_model(path);
    if (Violation v = check_mesh(model.mesh)) {
      return v;
    }
    // (preparing clusters the model too)
    if (model.mesh.F.rows() <= kPrepareFaces) {
      const Mesh mesh = model.mesh;
      const auto prepared = prepare_placement_model(std::move(model));
      return check_clusters(mesh, prepared->clusters());
    }
    if (model.mesh.F.rows() <= kClusterFaces) {
      return check_clusters(model.mesh, cluster_model(model.mesh));
    }
  } catch (const InputError& e) {
    return check_input_error(e, path);
  } catch (const std::exception& e) {
    return std::string("not an InputError: ") + e.what();
  }
  return std::nullopt;
}

// the fixed mesh of the cache target: a table (legs, a top, convex and concave clusters)
const Model& cache_mesh() {
  static const Model m = load_model("gen:table");
  return m;
}

}  // namespace

Violation load_model_input(std::string_view bytes) {
  if (bytes.empty()) {
    return std::nullopt;
  }
  static const char* const kExtensions[] = {"off", "ply", "obj", "stl"};
  const std::string name = std::string("input.") + kExtensions[uint8_t(bytes[0]) % 4];
  return load_and_use(write_input(name, bytes.substr(1)));
}

Violation read_pcd_input(std::string_view bytes) {
  return load_and_use(write_input("input.pcd", bytes));
}

Violation sweep_spec_input(std::string_view bytes) {
  // relative paths against the example spec's folder, so its robot file is found
  const std::string name = "input.yaml";
  try {
    const SweepSpecFile file = parse_sweep_spec(std::string(bytes), name, PLINTH_SWEEPS);
    if (file.spec.objects.empty() || file.spec.envs.empty()) {
      return "a spec was accepted without objects or environments";
    }
  } catch (const InputError& e) {
    if (e.problem().empty() || e.file().empty()) {
      return std::string("an InputError without a file or a problem: ") + e.what();
    }
  } catch (const std::exception& e) {
    return std::string("not an InputError: ") + e.what();
  }
  return std::nullopt;
}

Violation cache_entry_input(std::string_view bytes) {
  if (bytes.empty()) {
    return std::nullopt;
  }
  const fs::path dir = scratch() / "cache";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string_view rest = bytes.substr(1);
  const int mode = uint8_t(bytes[0]) % 4;
  try {
    if (mode < 2) {
      // planar clusters of the table: the entry wrapped intact (0) or as written (1)
      const Model& model = cache_mesh();
      const fs::path path =
          cache_entry_path(dir, kPlanarClustersEntry, planar_clusters_key(model.mesh, {}));
      if (mode == 0) {
        if (!write_cache_entry(path, kPlanarClustersEntry, planar_clusters_key(model.mesh, {}),
                               rest)) {
          throw std::runtime_error("cannot write the fuzz entry " + path.string());
        }
      } else {
        write_input("cache/" + path.filename().string(), rest);
      }
      const ClusteredModel clusters = cluster_model(model.mesh, {}, dir);
      if (Violation v = check_clusters(model.mesh, clusters)) {
        return v;
      }
      prepare_placement_model(Model(model), dir);
      return std::nullopt;
    }
    // a reachability map: wrapped intact (2) or as written (3), then queried
    const fs::path path = dir / "map.prm";
    if (mode == 2) {
      if (!write_cache_entry(path, kReachMapEntry, 0, rest)) {
        throw std::runtime_error("cannot write the fuzz entry " + path.string());
      }
    } else {
      write_input("cache/map.prm", rest);
    }
    try {
      const ReachMap map = read_reach_map(path);
      Eigen::Isometry3d X_BT = Eigen::Isometry3d::Identity();
      for (int k = 0; k < 8; ++k) {
        X_BT.translation() = map.origin + Eigen::Vector3d(k, k * 0.5, k * 0.25) * map.voxel;
        (void)map.reachable(X_BT);
      }
    } catch (const InputError& e) {
      return check_input_error(e, path.string());
    }
  } catch (const InputError& e) {
    return std::string("an InputError from an entry the cache should have replaced: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("not an InputError: ") + e.what();
  }
  return std::nullopt;
}

const std::vector<Target>& targets() {
  static const std::vector<Target> all = {{"load_model", load_model_input},
                                          {"read_pcd", read_pcd_input},
                                          {"sweep_spec", sweep_spec_input},
                                          {"cache_entry", cache_entry_input}};
  return all;
}

}  // namespace plinth::fuzz
