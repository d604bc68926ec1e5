// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 1 of the pipeline: any model file (or generated model) in, a repaired, measured mesh out.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>

#include "engine/mesh.h"
#include "engine/repair.h"
#include "engine/soup.h"
#include "kernels/grid_triangulation.h"

namespace plinth {

/// How the parts (meshes, nodes) of a multi-mesh file come in.
enum class PartMode {
  kMerge,  ///< one mesh: vertices welded across parts
  kKeep,   ///< parts kept apart: never welded together, each face knows its part
};

/// How to read and repair a model.
struct LoadOptions {
  PartMode parts = PartMode::kMerge;
  /// Weld tolerance in metres (after scaling); negative: kRelativeWeldTolerance times the
  /// bounding-box diagonal.
  double weld_tolerance = -1.0;
  /// Scale factor applied to the file's coordinates (unitless models, other units).
  double scale = 1.0;
  /// When > 0: scale so that the longest side of the bounding box is this many metres (instead
  /// of `scale`).
  double longest_side = 0.0;
  /// A face that lists one vertex twice in the file is an error instead of a dropped face.
  bool strict = false;
  /// Thresholds for organized point clouds.
  GridTriangulationOptions grid;
  /// A model with more triangles (its polygons' once split) or vertices than these is an error
  /// naming the file, before any repair (files are capped at 4 GiB before they are read).
  int64_t max_triangles = 50'000'000;
  int64_t max_vertices = 50'000'000;
  /// A model whose model_memory_estimate is over this many bytes is an error naming the file,
  /// before any repair; 0: three quarters of the machine's physical memory.
  int64_t max_memory = 0;
};

/// Bytes plinth needs at most to repair, cluster and prepare for placement a model of this
/// many triangles: 1,500 per triangle, above the peak resident memory measured for the whole
/// pipeline (a sweep's load, clustering, placement model and a query) on the TUM kitchen (1,340
/// per triangle, 95k triangles) and a 640 x 480 stereo capture (920, 410k triangles).
int64_t model_memory_estimate(int64_t triangles);

/// The memory cap `options` set (max_memory, or three quarters of physical memory when 0).
int64_t model_memory_limit(const LoadOptions& options);

/// Default weld tolerance relative to the bounding-box diagonal.
inline constexpr double kRelativeWeldTolerance = 1e-6;

/// Measurements of a repaired mesh.
struct MeshStats {
  int64_t vertices = 0;
  int64_t triangles = 0;
  int64_t parts = 0;              ///< meshes in the file (after merging: 1)
  int64_t components = 0;         ///< pieces joined across manifold edges
  int64_t border_edges = 0;       ///< edges with one face
  int64_t nonmanifold_edges = 0;  ///< edges with three or more faces
  bool closed = false;            ///< no border or non-manifold edge, consistently oriented
  std::optional<int64_t> genus;   ///< sum over closed components of (2 - Euler char.) / 2
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();
  double area = 0.0;             ///< m²
  std::optional<double> volume;  ///< m³, closed meshes only
  Eigen::Vector3d surface_centroid = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> volume_centroid;  ///< closed meshes only
};

/// A loaded, repaired and measured model.
struct Model {
  std::string source;  ///< file path or generated-model spec
  std::string format;  ///< e.g. "off", "ply binary_little_endian", "pcd binary_compressed"
  Mesh mesh;
  RepairReport repairs;
  MeshStats stats;
  double scale = 1.0;           ///< factor applied to the file's coordinates
  double weld_tolerance = 0.0;  ///< metres, as used
  /// Point clouds: points read, points missing (NaN), triangles cut by the thresholds.
  bool from_cloud = false;
  int64_t cloud_points = 0;
  int64_t cloud_invalid_points = 0;
  int64_t cloud_dropped_triangles = 0;

  /// The centre of mass plinth uses: the volume centroid when closed, else the surface centroid.
  Eigen::Vector3d centroid() const {
    return stats.volume_centroid ? *stats.volume_centroid : stats.surface_centroid;
  }
};

/// Load any model: a file (.off and .ply by plinth's strict readers, .pcd point clouds, and
/// everything else through assimp), a folder (its mesh files, sorted by name, as the parts of
/// one scene: a MORSE room) or a generated model `gen:NAME[:key=value,...]`.
/// Throws InputError naming the file for every problem with the input.
Model load_model(const std::string& source, const LoadOptions& options = {});

/// A part of a composed scene: a model source (a file, a folder of parts or a gen: model),
/// scaled by `scale` and then placed at X_WP.
struct ScenePart {
  std::string source;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  double scale = 1.0;
};

/// Load `parts` as one scene named `name` (each part's meshes scaled, posed and named after its
/// file, their faces numbered on across parts, as a folder's are), then repaired and measured as
/// one model with `options`. Throws InputError naming the part's file for bad input, and `name`
/// for a scene without parts.
Model load_scene(const std::vector<ScenePart>& parts, const std::string& name,
                 const LoadOptions& options = {});

/// Turn a reader's soup into a repaired, measured model (the second half of load_model).
Model build_model(Soup soup, const std::string& source, const LoadOptions& options);

/// Measure a repaired mesh given its topology (all but `parts`, which only the file knows).
MeshStats measure_mesh(const Mesh& mesh, const RepairedTopology& topology);

}  // namespace plinth
