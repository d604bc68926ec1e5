// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 3 of the pipeline (the paper's Section V): for an object, an environment and a clicked
// point, the poses at which the object rests or hangs stably on the environment near the click
// without collision. Frames: W is the environment's file frame, O the object's.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/clusters.h"
#include "engine/model.h"
#include "engine/reach.h"
#include "kernels/band_mask.h"
#include "kernels/cluster_samples.h"
#include "kernels/mesh_collision.h"
#include "kernels/ray_scene.h"
#include "kernels/support_raster.h"

namespace plinth {

/// The tests a candidate pose goes through, cheapest first; a rejected candidate records the
/// first one it failed.
enum class PlacementTest { kConvexity, kInclusion, kStability, kReach, kCollision };
inline constexpr int kPlacementTests = 5;

/// "convexity", "inclusion", "stability", "reach" or "collision".
const char* placement_test_name(PlacementTest t);

/// How a placement holds: resting on its support, or hanging below it (the CoG under the
/// contact plane, as a mug's handle on a bar).
enum class PlacementKind { kRest, kHang };

/// "rest" or "hang".
const char* placement_kind_name(PlacementKind k);

/// A clustered model ready for placement queries: its ray scene, its collision tree, the
/// samples of its clusters and what the parity test needs, built once and shared by every query
/// (queries may run from many threads).
class PlacementModel {
 public:
  /// Build the scene and trees of a loaded model and its clusters.
  PlacementModel(Model model, ClusteredModel clusters);
  PlacementModel(const PlacementModel&) = delete;
  PlacementModel& operator=(const PlacementModel&) = delete;

  const Model& model() const { return model_; }
  const ClusteredModel& clusters() const { return clusters_; }
  const RayScene& rays() const { return rays_; }
  /// The model's collision tree, made on first use (FCL builds it on one thread: about 90 ms for
  /// a 27k-triangle shelf, so a sweep builds the environments' beside its first jobs).
  const CollisionMesh& collision() const;
  /// The collision tree of the model's convex hull, over the model's own vertices (what
  /// mesh_distance_via_hull needs to measure clearance sooner), made on first use.
  const CollisionMesh& hull_collision() const;

  /// Contact candidate c: a cluster (c below the cluster count) or a hull facet (numbered on
  /// after the clusters: c - clusters().clusters.size() indexes hull_facets()).
  const Cluster& contact(int32_t c) const;
  /// Whether contact candidate c is a hull facet.
  bool is_hull_facet(int32_t c) const;
  /// The convex hull's facets that can hold the model up (its CoG over them) and that no contact
  /// cluster covers (same plane within 2 degrees and 2.5 mm): a mug on its side rests on its
  /// body and handle, which no planar cluster holds. As clusters: CONVEX, the facet's plane,
  /// centroid, area and polygon; no faces of the mesh.
  /// Made on first use (objects need them, environments never do).
  const std::vector<Cluster>& hull_facets() const;
  /// The largest cluster's area (contact candidates are measured against it).
  double largest_cluster_area() const;

  /// Samples of cluster c in its plane frame (boundary vertices and an in-face grid), made on
  /// first use.
  const std::vector<SurfaceSample>& samples(int32_t c) const;

  /// The convex hull (counter-clockwise, in contact candidate c's plane coordinates u, w) of
  /// the model's surface within `half_width` of c's plane: wherever a placement on c touches its
  /// support lies in it, so a gravity line outside it by the margin a rest needs cannot stand.
  /// Made on first use and kept (lock-free for the first half-width asked).
  const std::vector<Eigen::Vector2d>& slab_hull(int32_t c, double half_width) const;

  /// The convex hull (counter-clockwise, in cluster c's plane coordinates u, w) of where a ray
  /// straight down onto c's plane can land on c: c's own faces within `window` of the plane,
  /// and the faces within `slab` of it whose normals lie within acos(cos_angle) of its normal
  /// (coplanar faces, which count as c's). Whatever supports a placement on c lies in it, so a
  /// gravity line outside it by the margin a rest needs cannot stand. Made on first use for the
  /// first (window, slab, cos_angle) asked (null for others).
  const std::vector<Eigen::Vector2d>* coplanar_hull(int32_t c, double window, double slab,
                                                    double cos_angle) const;

  /// The raster of cluster c on its plane over the cluster's extent (kernels/support_raster):
  /// where a ray down onto it from half_width above needs no ray. Made on first use for the
  /// first half-width asked (null for others: cast the rays).
  const SupportRaster* support_raster(int32_t c, double half_width) const;

  /// Where the model's surface lies between heights lo and hi beyond cluster c's plane (along
  /// its outward normal), seen along that normal (kernels/band_mask): where a placement on c
  /// may be held off its support by another part of the model. Made on first use for the first
  /// band asked (null for others, and for hull facets, which the model never crosses).
  const BandMask* band_mask(int32_t c, double lo, double hi) const;

  /// The mesh's bounding box in its own frame.
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }

  /// The unit normal of face f as it winds (zero for a degenerate face).
  const Eigen::Vector3d& face_normal(int32_t f) const { return face_normals_[size_t(f)]; }

  /// The plane frame of cluster c: origin at its CoG, n its outward normal.
  PlaneFrame plane(int32_t c) const;

  /// How far the surface of contact candidate c reaches beyond its plane along its outward
  /// normal, metres: the largest offset of its faces' vertices (0 or more; 0 for a hull facet,
  /// which the model never crosses). Whatever a ray meets on c lies no farther out.
  double outward_extent(int32_t c) const;

  /// Whether p lies inside the solid of the mesh's closed components: along two of three fixed
  /// directions, the first face of a closed component that the ray from p meets faces away from
  /// p (seen from behind). Cavities (inner shells wound inward) and overlapping parts come out
  /// right; open parts are ignored, having no inside.
  bool inside_solid(const Eigen::Vector3d& p) const;

  /// The collision tree for clearance from cluster c: every face but c's, and with
  /// `above_only` none lying wholly below c's plane (within `slab`: the support's own body),
  /// made on first use (once, and different clusters' at once from several threads).
  const CollisionMesh& clearance_mesh(int32_t c, bool above_only, double slab = 0.005) const;

 private:
  Model model_;
  ClusteredModel clusters_;
  RayScene rays_;
  mutable std::once_flag collision_once_;
  mutable std::unique_ptr<CollisionMesh> collision_;
  Eigen::AlignedBox3d bounds_;
  mutable std::once_flag facets_once_;
  mutable MatX3i hull_;                                        // the convex hull's triangles
  mutable std::vector<Cluster> facets_;                        // its usable facets
  mutable std::vector<std::vector<int32_t>> facet_triangles_;  // rows of hull_ per facet
  mutable std::once_flag hull_collision_once_;
  mutable std::unique_ptr<CollisionMesh> hull_collision_;  // the tree of hull_
  mutable std::unique_ptr<std::once_flag[]> facet_sample_once_;
  mutable std::vector<std::vector<SurfaceSample>> facet_samples_;
  std::vector<Eigen::Vector3d> face_normals_;  // #F, made once: rays ask for them by the million
  std::vector<double> outward_extent_;         // per cluster
  std::vector<uint8_t> face_closed_;           // #F: the face's component is closed
  std::vector<int32_t> face_component_;        // #F
  int32_t components_ = 0;
  mutable std::unique_ptr<std::once_flag[]> sample_once_;
  mutable std::vector<std::vector<SurfaceSample>> samples_;
  mutable std::once_flag slab_once_;
  mutable double slab_half_width_ = -1;  // of slab_hulls_
  mutable std::unique_ptr<std::once_flag[]> slab_hull_once_;
  mutable std::vector<std::vector<Eigen::Vector2d>> slab_hulls_;  // per contact candidate
  mutable std::mutex slab_mutex_;                                 // guards other_slab_hulls_
  mutable std::map<std::pair<int32_t, double>, std::vector<Eigen::Vector2d>> other_slab_hulls_;
  mutable std::unique_ptr<std::once_flag[]> raster_once_;
  mutable std::vector<std::unique_ptr<SupportRaster>> rasters_;
  mutable std::atomic<double> raster_half_width_{-1};  // of the rasters kept
  mutable std::once_flag coplanar_once_;
  mutable std::array<double, 3> coplanar_key_{};  // window, slab, cos_angle of the hulls kept
  mutable std::unique_ptr<std::once_flag[]> coplanar_hull_once_;
  mutable std::vector<std::vector<Eigen::Vector2d>> coplanar_hulls_;  // per cluster
  mutable std::once_flag band_once_;
  mutable double band_lo_ = 0, band_hi_ = 0;  // of the masks kept
  mutable std::unique_ptr<std::once_flag[]> mask_once_;
  mutable std::vector<std::unique_ptr<BandMask>> masks_;
  mutable std::unique_ptr<std::once_flag[]> clearance_once_;  // 2 per cluster
  mutable std::vector<std::array<std::unique_ptr<CollisionMesh>, 2>> clearance_;
};

/// Load, repair and cluster a model (clusters cached in cache_dir when given) and prepare it for
/// placement queries. Throws InputError naming the file for bad input.
std::unique_ptr<PlacementModel> load_placement_model(const std::string& source,
                                                     const LoadOptions& options = {},
                                                     const std::filesystem::path& cache_dir = {});

/// Cluster a loaded model (cached in cache_dir when given) and prepare it for placement queries.
std::unique_ptr<PlacementModel> prepare_placement_model(
    Model model, const std::filesystem::path& cache_dir = {});

/// Options of a placement query (defaults: the paper's eight poses per cluster pair, and the
/// original code's 1 mm lift for the collision test).
struct PlacementOptions {
  /// Turns about the contact normal per target point: 4 gives 0, 90, 180, 270 degrees.
  int yaw_steps = 4;
  /// Direction of gravity in W (its length is ignored).
  Eigen::Vector3d gravity_W = -Eigen::Vector3d::UnitZ();
  /// Demand inclusion for CV-CV pairs too (the object's cluster within the environment's): no
  /// overhang, at the cost of the paper's placements across narrow convex supports.
  bool full_support = false;
  /// Put every candidate through every test and report all feasible placements; otherwise stop
  /// at the first feasible candidate in rank order (as the paper's planner does).
  bool all = false;
  /// Only the candidates with the object cluster's CoG on the projected click (none aimed at an
  /// environment cluster's CoG): whether the object can go at the click itself, as a heatmap
  /// asks of each cell.
  bool click_only = false;
  /// The collision test lifts the touching pose this far along the contact normal, metres.
  double lift_margin = 1e-3;
  /// The click must lie within this distance of the environment's surface, metres.
  double click_tolerance = 0.02;
  /// Besides the cluster at the click, the environment clusters within this distance, metres.
  double click_radius = 0.0;
  /// Coulomb friction: a support steeper than atan(friction) cannot hold the object.
  double friction = 0.8;
  /// Smallest stability margin (CoG line to support hull edge) of a resting placement, metres.
  double min_margin = 0.001;
  /// Smallest angle a resting object must be tipped through before it falls (its margin seen
  /// from its CoG), radians: a tall object on a narrow strip stays in theory and falls at the
  /// first nudge (the referee's drop is one).
  double min_tip_angle = 8.0 * 3.14159265358979323846 / 180.0;
  /// A resting object whose lowest touching points lie on a plane tilted more than this from its
  /// cluster's fitted plane would turn that far as it settles: not a rest there, radians.
  double max_settle_tilt = 3.0 * 3.14159265358979323846 / 180.0;
  /// A sample supports the object where the touching object is within this distance of the
  /// environment, metres, or within twice the support's roughness under the object when that is
  /// more (the lowest points of a curved or faceted cluster touch; a scanned table's bumps).
  double support_tolerance = 0.00025;
  /// Half the window of the inclusion and support rays about the common plane, metres: more than
  /// the clusters' slab thickness (5 mm) on both sides.
  double ray_window = 0.012;
  /// Inclusion holds when at most this fraction of the contained side's samples land off the
  /// other cluster (captured surfaces have dropouts and bumps; 0 is the paper's strict test).
  double inclusion_tolerance = 0.1;
  /// Measure each reported placement's clearance (an FCL distance query against the whole
  /// environment, the costliest step of a first-feasible query); NaN when off.
  bool clearance = true;
  /// A ray sample lands on a cluster when its first hit is one of the cluster's faces, or a face
  /// coplanar with it: within coplanar_slab of the common plane and coplanar_angle of its normal
  /// (a noisy captured table breaks into many small coplanar clusters that hold together).
  double coplanar_slab = 0.005;
  double coplanar_angle = 30.0 * 3.14159265358979323846 / 180.0;
  /// Points on the object (frame O) whose clusters are the only contact candidates; empty: every
  /// contact cluster (those above the minimum area).
  std::vector<Eigen::Vector3d> contact_points_O;
  /// Hull facets smaller than this fraction of the largest cluster are not contact candidates.
  double min_facet_ratio = 1e-3;
  /// A contact point must lie within this distance of the object's surface, metres.
  double contact_tolerance = 0.01;
  /// Reject, before any ray, the candidates whose gravity line misses the hull of the object's
  /// surface near the common plane (PlacementModel::slab_hull) or the hull of the environment's
  /// surface that counts as its cluster's (PlacementModel::coplanar_hull) by the margin a rest
  /// needs: the same placements, found sooner (some candidates that the inclusion rays would
  /// reject are counted as stability's). Off only to check that it changes no answer.
  bool stability_bound = true;
  /// Stop a candidate's rays once its lift shows it held off its support by another part of the
  /// object (more overlap than any touching sample can have), casting first where the
  /// object's band mask puts such parts (PlacementModel::band_mask): the same placements and
  /// rejection counts, sooner. Off only to check that it changes no answer.
  bool held_off_bound = true;
  /// When > 0: the query stops once it has run this long, seconds, throwing QueryTimeout (a
  /// sweep records the job as timed out); checked between candidates. Not a search setting: a
  /// sweep's fingerprint leaves it out.
  double time_limit_s = 0;
  /// The robot that must reach each placement (after stability, before collision); unset: no
  /// reach test.
  std::optional<ReachOptions> reach;
};

/// A feasible placement.
struct Placement {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< the object's frame in W, touching
  int32_t object_cluster = -1;  ///< -1 when the object rests on a hull facet
  int32_t hull_facet = -1;      ///< index into PlacementModel::hull_facets(), or -1
  int32_t env_cluster = -1;
  PlacementKind kind = PlacementKind::kRest;
  bool at_click = false;  ///< the object cluster's CoG on the projected click (else on the ECoG)
  double yaw = 0;         ///< turn about the contact normal, radians
  double margin = 0;      ///< signed distance of the CoG line to the support hull's edge, metres
  /// Distance to the rest of the environment, metres: everything but the supporting cluster and,
  /// when resting, but what lies below the support plane (the support's own body); infinity
  /// when nothing is left.
  double clearance = 0;
  double click_distance = 0;  ///< from the object cluster's CoG to the click, metres
  /// With a robot: the joints holding the object there and at the pre-place pose (empty
  /// without one), from exact IK.
  Eigen::VectorXd q_reach, q_preplace;
  /// With a robot: whether the reachability map passed it before exact IK confirmed it.
  bool reach_by_map = false;
};

/// How the reach test answered, with a robot.
struct ReachCounts {
  int64_t map_rejected = 0;  ///< candidates the reachability map rejected
  int64_t ik_rejected = 0;   ///< candidates exact IK rejected (map: that it had passed)
  int64_t ik_confirmed = 0;  ///< candidates exact IK passed
};

/// The answer to one query.
struct PlacementResult {
  std::vector<Placement> placements;                ///< ranked, best first
  std::array<int64_t, kPlacementTests> rejected{};  ///< by the first test each candidate failed
  int64_t candidates = 0;                           ///< poses generated
  int64_t evaluated = 0;                            ///< poses tested (all of them with `all`)
  int64_t rays = 0;                                 ///< inclusion, support and lift rays cast
  Eigen::Vector3d p_WK = Eigen::Vector3d::Zero();   ///< the surface point nearest the click
  int32_t click_cluster = -1;                       ///< the environment cluster there
  std::vector<int32_t> env_clusters;                ///< environment clusters tried
  std::vector<int32_t> object_clusters;             ///< object clusters tried
  ReachCounts reach;                                ///< with a robot: which answered the reach test
  std::string note;   ///< why there is no placement, when there is none
  double time_s = 0;  ///< the query's wall time
};

/// A query that ran past PlacementOptions::time_limit_s.
class QueryTimeout : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Find where `object` can be set down on `env` near the click p_WClick (the paper's Section V).
///
/// Candidates: each object contact cluster paired with the environment cluster at the click
/// (and those within click_radius); the object cluster's outer normal turned against the
/// environment cluster's, its CoG put on the projected click and on the ECoG, turned about the
/// normal by yaw_steps. Tests, cheapest first: convexity (Theorem 1); inclusion by rays
/// (Theorem 2), where CV ⊂ CC and CV ⊂ NC test the object cluster's samples against the
/// environment cluster and CC ⊃ CV, NC ⊃ CV test the environment cluster across its width
/// where the object cluster spans it (a bar through a handle), NC-NC either way; stability (the
/// hanging rule, then Algorithm 1 on the convex hull of the samples supported by both clusters,
/// with the support's slope within friction; a hang needs an object cluster that is not CONVEX,
/// else it must pass Algorithm 1 too); collision (FCL, the touching pose lifted by
/// lift_margin) and the parity test against closed environment parts.
///
/// With `memo`, the outcomes of candidates aimed at an environment cluster's CoG (the same for
/// every click) are taken from it or kept in it: the same answer, each such candidate tested once
/// over a sweep's clicks (rays counts only the rays this query cast).
///
/// Throws InputError naming the environment when the click is farther than click_tolerance from
/// its surface, and naming the object when a contact point is off its surface.
class PlacementMemo;
PlacementResult place(const PlacementModel& object, const PlacementModel& env,
                      const Eigen::Vector3d& p_WClick, const PlacementOptions& options = {},
                      PlacementMemo* memo = nullptr);

/// The click-independent candidates' outcomes for the queries of one object on one environment
/// with one set of options (a sweep's clicks), compact: a rejected candidate keeps its test and
/// reach answers, a feasible one its placement. Thread-safe.
class PlacementMemo {
 public:
  PlacementMemo();
  ~PlacementMemo();
  PlacementMemo(const PlacementMemo&) = delete;
  PlacementMemo& operator=(const PlacementMemo&) = delete;
  /// Candidates kept.
  size_t size() const;
  struct Impl;

 private:
  friend PlacementResult place(const PlacementModel&, const PlacementModel&, const Eigen::Vector3d&,
                               const PlacementOptions&, PlacementMemo*);
  std::unique_ptr<Impl> impl_;
};

}  // namespace plinth
