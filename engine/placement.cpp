// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/placement.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <numeric>
#include <span>
#include <sstream>

#include "engine/error.h"
#include "kernels/convex_hull_2d.h"
#include "kernels/convex_hull_3d.h"
#include "kernels/face_adjacency.h"
#include "kernels/face_components.h"
#include "kernels/grid_cells.h"
#include "kernels/parallel_for.h"
#include "kernels/polygon_margin.h"
#include "kernels/settle_support.h"
#include "kernels/slab_section.h"

namespace plinth {

const char* placement_test_name(PlacementTest t) {
  switch (t) {
    case PlacementTest::kConvexity:
      return "convexity";
    case PlacementTest::kInclusion:
      return "inclusion";
    case PlacementTest::kStability:
      return "stability";
    case PlacementTest::kReach:
      return "reach";
    case PlacementTest::kCollision:
      return "collision";
  }
  return "?";
}

const char* placement_kind_name(PlacementKind k) {
  return k == PlacementKind::kHang ? "hang" : "rest";
}

// ---- PlacementModel ----

PlacementModel::PlacementModel(Model model, ClusteredModel clusters)
    : model_(std::move(model)),
      clusters_(std::move(clusters)),
      rays_(model_.mesh.V, model_.mesh.F) {
  const Mesh& mesh = model_.mesh;
  const int64_t nf = mesh.F.rows();

  // closed components (every edge shared by exactly two of its faces): the parity test's solids
  const FaceAdjacency adjacency = face_adjacency(mesh.F, mesh.V.rows());
  const FaceComponents components = face_components(adjacency, nf, true);
  const std::vector<int32_t>& component = components.component;
  std::vector<uint8_t> closed(size_t(components.count), 1);
  for (size_t e = 0; e < adjacency.num_edges(); ++e) {
    if (adjacency.edge_valence(e) != 2) {
      for (int64_t k = adjacency.edge_face_offsets[e]; k < adjacency.edge_face_offsets[e + 1];
           ++k) {
        closed[size_t(component[size_t(adjacency.edge_faces[size_t(k)])])] = 0;
      }
    }
  }
  face_closed_.resize(size_t(nf));
  for (int64_t f = 0; f < nf; ++f) {
    face_closed_[size_t(f)] = closed[size_t(component[size_t(f)])];
  }

  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    bounds_.extend(mesh.V.row(v).transpose());
  }

  // the faces' unit normals as they wind
  face_normals_.resize(size_t(nf));
  for (int64_t f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    face_normals_[size_t(f)] = (b - a).cross(c - a).normalized();
  }

  // each cluster's farthest vertex beyond its plane
  const size_t nc = clusters_.clusters.size();
  outward_extent_.assign(nc, 0.0);
  for (const Cluster& k : clusters_.clusters) {
    double& extent = outward_extent_[size_t(k.id)];
    for (const int32_t f : k.faces) {
      for (int j = 0; j < 3; ++j) {
        extent = std::max(extent, (mesh.V.row(mesh.F(f, j)).transpose() - k.p_MC).dot(k.n_M));
      }
    }
  }

  raster_once_ = std::make_unique<std::once_flag[]>(nc);
  rasters_.resize(nc);
  coplanar_hull_once_ = std::make_unique<std::once_flag[]>(nc);
  coplanar_hulls_.resize(nc);
  mask_once_ = std::make_unique<std::once_flag[]>(nc);
  masks_.resize(nc);
  sample_once_ = std::make_unique<std::once_flag[]>(nc);
  samples_.resize(nc);
  clearance_once_ = std::make_unique<std::once_flag[]>(2 * nc);
  clearance_.resize(nc);
}

const CollisionMesh& PlacementModel::collision() const {
  std::call_once(collision_once_, [&] {
    collision_ = std::make_unique<CollisionMesh>(model_.mesh.V, model_.mesh.F);
  });
  return *collision_;
}

const CollisionMesh& PlacementModel::hull_collision() const {
  std::call_once(hull_collision_once_, [&] {
    hull_facets();  // makes hull_
    hull_collision_ =
        std::make_unique<CollisionMesh>(model_.mesh.V, hull_, CollisionMesh::ConvexHull{});
  });
  return *hull_collision_;
}

const std::vector<Cluster>& PlacementModel::hull_facets() const {
  std::call_once(facets_once_, [&] {
    const Mesh& mesh = model_.mesh;
    // the convex hull's facets that can hold the object up (its CoG over them) and that no
    // CONVEX contact cluster already covers, as contact candidates numbered after the clusters
    // (a scanned box's face often clusters as NOTCLASSIFIED, which Theorem 2 keeps off a table)
    hull_ = convex_hull_3d(mesh.V);
    const Eigen::Vector3d p_OG = model_.centroid();
    const int32_t first = int32_t(clusters_.clusters.size());
    for (const HullFacet& h : plinth::hull_facets(mesh.V, hull_)) {
      Cluster k;
      k.n_M = h.n;
      k.p_MC = h.centroid;
      k.area = h.area;
      k.convexity = Convexity::kConvex;
      k.u_M = k.n_M.unitOrthogonal();
      k.w_M = k.n_M.cross(k.u_M);
      std::vector<Eigen::Vector2d> corners;
      for (const int32_t v : h.vertices) {
        const Eigen::Vector3d d = mesh.V.row(v).transpose() - k.p_MC;
        corners.emplace_back(d.dot(k.u_M), d.dot(k.w_M));
      }
      k.hull = convex_hull_2d(std::move(corners));
      const Eigen::Vector3d g = p_OG - k.p_MC;
      if (k.hull.size() < 3 ||
          convex_polygon_margin(k.hull, Eigen::Vector2d(g.dot(k.u_M), g.dot(k.w_M))) <= 0) {
        continue;
      }
      const bool covered =
          std::any_of(clusters_.clusters.begin(), clusters_.clusters.end(), [&](const Cluster& c) {
            return c.contact && c.convexity == Convexity::kConvex &&
                   c.n_M.dot(k.n_M) > std::cos(2.0 * std::numbers::pi / 180) &&
                   std::abs((c.p_MC - k.p_MC).dot(k.n_M)) < 2.5e-3;
          });
      if (covered) {
        continue;
      }
      k.rectangle = min_area_rectangle(k.hull);
      k.id = first + int32_t(facets_.size());
      facet_triangles_.push_back(h.triangles);
      facets_.push_back(std::move(k));
    }

    facet_sample_once_ = std::make_unique<std::once_flag[]>(facets_.size());
    facet_samples_.resize(facets_.size());
  });
  return facets_;
}

double PlacementModel::largest_cluster_area() const {
  double largest = 0;
  for (const Cluster& k : clusters_.clusters) {
    largest = std::max(largest, k.area);
  }
  return largest;
}

const Cluster& PlacementModel::contact(int32_t c) const {
  const size_t n = clusters_.clusters.size();
  return size_t(c) < n ? clusters_.clusters[size_t(c)] : hull_facets()[size_t(c) - n];
}

bool PlacementModel::is_hull_facet(int32_t c) const {
  return size_t(c) >= clusters_.clusters.size();
}

PlaneFrame PlacementModel::plane(int32_t c) const {
  const Cluster& k = contact(c);
  return PlaneFrame{k.p_MC, k.u_M, k.w_M, k.n_M};
}

double PlacementModel::outward_extent(int32_t c) const {
  return is_hull_facet(c) ? 0.0 : outward_extent_[size_t(c)];
}

const std::vector<SurfaceSample>& PlacementModel::samples(int32_t c) const {
  // about 96 grid points over the cluster's area, and up to 96 boundary vertices (of a hull
  // facet: over its hull triangles, which span the gaps between the object's touching parts)
  const size_t n = clusters_.clusters.size();
  const Cluster& k = contact(c);
  const double spacing = std::max(std::sqrt(k.area / 96.0), 1e-5);
  if (size_t(c) < n) {
    std::call_once(sample_once_[size_t(c)], [&] {
      samples_[size_t(c)] =
          cluster_samples(model_.mesh.V, model_.mesh.F, k.faces, plane(c), spacing, 96, 1e-6);
    });
    return samples_[size_t(c)];
  }
  const size_t f = size_t(c) - n;
  std::call_once(facet_sample_once_[f], [&] {
    facet_samples_[f] =
        cluster_samples(model_.mesh.V, hull_, facet_triangles_[f], plane(c), spacing, 96, 1e-6);
  });
  return facet_samples_[f];
}

const std::vector<Eigen::Vector2d>& PlacementModel::slab_hull(int32_t c, double half_width) const {
  // a slot per contact candidate (the hull facets counted) for the first half-width asked
  std::call_once(slab_once_, [&] {
    slab_half_width_ = half_width;
    const size_t n = clusters_.clusters.size() + hull_facets().size();
    slab_hull_once_ = std::make_unique<std::once_flag[]>(n);
    slab_hulls_.resize(n);
  });
  // the hull of the surface's section by the slab
  // (a section of the whole mesh: most of its points lie inside, and are dropped before the sort)
  const auto make = [&] {
    std::vector<Eigen::Vector2d> points =
        slab_section_points(model_.mesh.V, model_.mesh.F, plane(c), half_width);
    drop_inner_points(points);
    return convex_hull_2d(std::move(points));
  };
  if (half_width == slab_half_width_) {
    std::call_once(slab_hull_once_[size_t(c)], [&] { slab_hulls_[size_t(c)] = make(); });
    return slab_hulls_[size_t(c)];
  }
  // (other half-widths: kept too, under a lock)
  const std::lock_guard<std::mutex> lock(slab_mutex_);
  const auto [it, made] = other_slab_hulls_.try_emplace({c, half_width});
  if (made) {
    it->second = make();
  }
  return it->second;
}

const SupportRaster* PlacementModel::support_raster(int32_t c, double half_width) const {
  // kept for one half-width
  // (read first: a compare-and-swap on every call would make the threads fight over the line)
  if (raster_half_width_.load() < 0) {
    double kept = -1;
    raster_half_width_.compare_exchange_strong(kept, half_width);
  }
  if (raster_half_width_.load() != half_width) {
    return nullptr;
  }
  // (over the cluster's faces and its bounding rectangle, where the environment grids sample)
  std::call_once(raster_once_[size_t(c)], [&] {
    const Cluster& k = clusters_.clusters[size_t(c)];
    const Eigen::Vector2d a = 0.5 * k.rectangle.size.x() * k.rectangle.axis;
    const Eigen::Vector2d b =
        0.5 * k.rectangle.size.y() * Eigen::Vector2d(-k.rectangle.axis.y(), k.rectangle.axis.x());
    const std::array<Eigen::Vector2d, 4> corners = {
        k.rectangle.center - a - b, k.rectangle.center + a - b, k.rectangle.center + a + b,
        k.rectangle.center - a + b};
    rasters_[size_t(c)] = std::make_unique<SupportRaster>(build_support_raster(
        model_.mesh.V, model_.mesh.F, plane(c), k.faces, half_width, 1024, 16, 0.005, corners));
  });
  return rasters_[size_t(c)].get();
}

const std::vector<Eigen::Vector2d>* PlacementModel::coplanar_hull(int32_t c, double window,
                                                                  double slab,
                                                                  double cos_angle) const {
  // kept for one (window, slab, angle)
  const std::array<double, 3> key = {window, slab, cos_angle};
  std::call_once(coplanar_once_, [&] { coplanar_key_ = key; });
  if (key != coplanar_key_) {
    return nullptr;
  }
  std::call_once(coplanar_hull_once_[size_t(c)], [&] {
    const Mesh& mesh = model_.mesh;
    const Cluster& k = clusters_.clusters[size_t(c)];
    // the cluster's faces within the window, and the other faces facing its way within the slab
    // (each widened by 10 micrometres: the rays are cast in single precision)
    constexpr double kRounding = 1e-5;
    std::vector<int32_t> coplanar;
    for (int32_t f = 0; f < int32_t(mesh.F.rows()); ++f) {
      if (clusters_.face_cluster[size_t(f)] != c && face_normal(f).dot(k.n_M) >= cos_angle) {
        coplanar.push_back(f);
      }
    }
    std::vector<Eigen::Vector2d> points;
    slab_section_points(mesh.V, mesh.F, k.faces, plane(c), window + kRounding, points);
    slab_section_points(mesh.V, mesh.F, coplanar, plane(c), slab + kRounding, points);
    drop_inner_points(points);
    coplanar_hulls_[size_t(c)] = convex_hull_2d(std::move(points));
  });
  return &coplanar_hulls_[size_t(c)];
}

const BandMask* PlacementModel::band_mask(int32_t c, double lo, double hi) const {
  // kept for one band
  std::call_once(band_once_, [&] {
    band_lo_ = lo;
    band_hi_ = hi;
  });
  if (lo != band_lo_ || hi != band_hi_ || is_hull_facet(c)) {
    return nullptr;
  }
  std::call_once(mask_once_[size_t(c)], [&] {
    masks_[size_t(c)] = std::make_unique<BandMask>(
        plinth::band_mask(model_.mesh.V, model_.mesh.F, plane(c), lo, hi));
  });
  return masks_[size_t(c)].get();
}

bool PlacementModel::inside_solid(const Eigen::Vector3d& p) const {
  if (std::none_of(face_closed_.begin(), face_closed_.end(), [](uint8_t c) { return c != 0; })) {
    return false;
  }
  // along three skew directions, the first face of a closed part: seen from behind (its outward
  // normal along the ray) means p is inside; two votes of three decide
  static const std::array<Eigen::Vector3d, 3> directions = {
      Eigen::Vector3d(0.5773, 0.5774, 0.5775), Eigen::Vector3d(-0.6181, 0.3337, 0.7119),
      Eigen::Vector3d(0.2113, -0.8719, -0.4417)};
  std::vector<int32_t> faces;
  int votes = 0;
  for (const Eigen::Vector3d& d : directions) {
    rays_.all_hits(p, d, std::numeric_limits<double>::infinity(), 4096, faces);
    for (const int32_t f : faces) {
      if (!face_closed_[size_t(f)]) {
        continue;
      }
      votes += face_normal(f).dot(d) > 0 ? 1 : 0;
      break;
    }
  }
  return votes >= 2;
}

const CollisionMesh& PlacementModel::clearance_mesh(int32_t c, bool above_only, double slab) const {
  // (made once each, and clusters' meshes at once: a tree over the environment takes
  // milliseconds to build, and one lock over all of them held the other threads waiting)
  std::unique_ptr<CollisionMesh>& slot = clearance_[size_t(c)][above_only ? 1 : 0];
  std::call_once(clearance_once_[2 * size_t(c) + (above_only ? 1 : 0)], [&] {
    const Cluster& k = clusters_.clusters[size_t(c)];
    const MatX3d& V = model_.mesh.V;
    const MatX3i& F = model_.mesh.F;
    std::vector<int32_t> faces;
    faces.reserve(size_t(F.rows()));
    for (int32_t f = 0; f < int32_t(F.rows()); ++f) {
      if (clusters_.face_cluster[size_t(f)] == c) {
        continue;
      }
      bool below = above_only;
      for (int j = 0; j < 3 && below; ++j) {
        below = (V.row(F(f, j)).transpose() - k.p_MC).dot(k.n_M) <= slab;
      }
      if (!below) {
        faces.push_back(f);
      }
    }
    slot = std::make_unique<CollisionMesh>(V, F, faces);
  });
  return *slot;
}

std::unique_ptr<PlacementModel> load_placement_model(const std::string& source,
                                                     const LoadOptions& options,
                                                     const std::filesystem::path& cache_dir) {
  return prepare_placement_model(load_model(source, options), cache_dir);
}

std::unique_ptr<PlacementModel> prepare_placement_model(Model model,
                                                        const std::filesystem::path& cache_dir) {
  ClusteredModel clusters = cluster_model(model.mesh, {}, cache_dir);
  return std::make_unique<PlacementModel>(std::move(model), std::move(clusters));
}

// ---- the search ----

namespace {

// Theorem 1: the object-environment convexity pairs that can keep contact
bool applicable(Convexity object, Convexity env) {
  const bool cc_o = object == Convexity::kConcave, cc_e = env == Convexity::kConcave;
  const bool nc_o = object == Convexity::kNotClassified, nc_e = env == Convexity::kNotClassified;
  return !((cc_o && cc_e) || (nc_o && cc_e) || (cc_o && nc_e));
}

// which inclusion Theorem 2 demands of a pair
struct InclusionRule {
  bool object_in_env = false;  // CV ⊂ CC, CV ⊂ NC (and CV-CV with full support)
  bool env_in_object = false;  // CC ⊃ CV, NC ⊃ CV
  bool either = false;         // NC-NC: one of the two
};

InclusionRule inclusion_rule(Convexity object, Convexity env, bool full_support) {
  const bool cv_o = object == Convexity::kConvex, cv_e = env == Convexity::kConvex;
  InclusionRule r;
  if (cv_o && cv_e) {
    r.object_in_env = full_support;
  } else if (cv_o) {
    r.object_in_env = true;  // CV-CC, CV-NC
  } else if (cv_e) {
    r.env_in_object = true;  // CC-CV, NC-CV
  } else {
    r.either = true;  // NC-NC
  }
  return r;
}

// one candidate pose
struct Candidate {
  int32_t object_cluster;
  int32_t env_cluster;
  bool at_click;
  int yaw_index;
  double yaw;
  Eigen::Vector3d p_WT;  // where the object cluster's CoG goes
  double click_distance;
  double object_area;
};

// what the tests found for a candidate
struct Outcome {
  bool feasible = false;
  int64_t rays = 0;  // rays cast
  PlacementTest rejected_by = PlacementTest::kConvexity;
  Placement placement;
  ReachCounts reach;  // the reach test's answer, counted
};

// a ray sample on the common plane and what its two rays found
struct RaySample {
  Eigen::Vector2d p_E;      // in the environment cluster's plane coordinates (u, w about CoG)
  bool from_object;         // one of the object cluster's own samples
  bool object_known;        // the object's surface there is known without a ray (a cluster's)
  bool cast_up = false;     // an upward ray was cast (the object may be there)
  bool cast_down = false;   // a downward ray was cast (the support raster did not decide)
  bool hit_env = false;     // the downward ray met the environment within the window
  bool hit_object = false;  // the upward ray met the object (known for object samples)
  bool on_env = false;      // ... and its first hit is the environment cluster
  bool on_object = false;   // ... and its first hit is the object cluster
  double z_env = 0;         // environment surface height along n_E at the first hit
  double z_object = 0;      // object surface height along n_E at the first hit
};

// the object's pose for a candidate: its cluster's normal against n_E, turned by yaw, its
// cluster's CoG on the target
Eigen::Isometry3d candidate_pose(const Cluster& o, const Eigen::Vector3d& n_E, const Candidate& c) {
  const Eigen::Quaterniond q_align = Eigen::Quaterniond::FromTwoVectors(o.n_M, -n_E);
  const Eigen::Matrix3d R_WO =
      Eigen::AngleAxisd(c.yaw, n_E).toRotationMatrix() * q_align.toRotationMatrix();
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = R_WO;
  X_WO.translation() = c.p_WT - R_WO * o.p_MC;
  return X_WO;
}

// the map from a contact candidate's plane coordinates (PlacementModel::plane) to the
// environment cluster's, the object posed at X_WO: affine, as the pose lays the one plane on
// the other
struct PlaneToEnv {
  Eigen::Vector2d origin, du, dw;  // where (0, 0) goes, and the images of the plane's u and w

  PlaneToEnv(const PlaneFrame& plane, const Cluster& e, const Eigen::Isometry3d& X_WO) {
    const Eigen::Vector3d d0 = X_WO * plane.origin - e.p_MC;
    const Eigen::Vector3d u_W = X_WO.linear() * plane.u, w_W = X_WO.linear() * plane.w;
    origin = Eigen::Vector2d(d0.dot(e.u_M), d0.dot(e.w_M));
    du = Eigen::Vector2d(u_W.dot(e.u_M), u_W.dot(e.w_M));
    dw = Eigen::Vector2d(w_W.dot(e.u_M), w_W.dot(e.w_M));
  }

  // (written out: Eigen's expression was left as an out-of-line loop)
  Eigen::Vector2d operator()(const Eigen::Vector2d& uw) const {
    return Eigen::Vector2d(origin.x() + uw.x() * du.x() + uw.y() * dw.x(),
                           origin.y() + uw.x() * du.y() + uw.y() * dw.y());
  }
};

// the hull of the object's surface within half_width of contact candidate c's plane
// (PlacementModel::slab_hull), posed by `to_env`, in the environment cluster's coordinates,
// counter-clockwise
std::vector<Eigen::Vector2d> slab_region(const PlacementModel& object, int32_t c,
                                         const PlaneToEnv& to_env, double half_width) {
  const std::vector<Eigen::Vector2d>& hull = object.slab_hull(c, half_width);
  // (the object's plane faces the environment's: the hull turns the other way round there)
  std::vector<Eigen::Vector2d> region(hull.size());
  for (size_t k = 0; k < hull.size(); ++k) {
    region[hull.size() - 1 - k] = to_env(hull[k]);
  }
  return region;
}

// the indices [first, last) for a range-for (std::views::iota trips clang 14 over libstdc++ 12's
// ranges, and the sanitizer build is clang's)
struct IndexRun {
  struct Iterator {
    size_t k;
    size_t operator*() const { return k; }
    Iterator& operator++() {
      ++k;
      return *this;
    }
    bool operator!=(const Iterator& other) const { return k != other.k; }
  };
  size_t first, last;
  Iterator begin() const { return {first}; }
  Iterator end() const { return {last}; }
};

// the ray samples of one candidate at X_WO: points of the common plane in the environment
// cluster's coordinates, each cast down onto the environment and, where that met it and the
// object's surface there is not known, up onto the object, within ray_window of the plane;
// `counter` counts the rays cast. An upward ray can only meet the object's surface within the
// window, whose hull on the plane is `slab_region`: outside that hull's box no upward ray is
// cast (it would miss)
class CandidateRays {
 public:
  CandidateRays(const PlacementModel& object, const PlacementModel& env, const Cluster& o,
                const Cluster& e, bool facet, const Eigen::Isometry3d& X_WO,
                const PlacementOptions& options, const std::vector<Eigen::Vector2d>& slab_region,
                int64_t& counter)
      : object_(object),
        env_(env),
        o_(o),
        e_(e),
        facet_(facet),
        X_WO_(X_WO),
        X_OW_(X_WO.inverse()),
        options_(options),
        h_(options.ray_window),
        cos_coplanar_(std::cos(options.coplanar_angle)),
        env_raster_(env.support_raster(e.id, options.ray_window)),
        counter_(counter) {
    // the common plane's coordinates in the object cluster's plane: an affine map
    const PlaneFrame plane_O = object.plane(o.id);
    const Eigen::Vector3d p_O0 = X_OW_ * e.p_MC - plane_O.origin;
    uw0_ = Eigen::Vector2d(p_O0.dot(plane_O.u), p_O0.dot(plane_O.w));
    const auto to_object = [&](const Eigen::Vector3d& d_W) {
      const Eigen::Vector3d d_O = X_OW_.linear() * d_W;
      return Eigen::Vector2d(d_O.dot(plane_O.u), d_O.dot(plane_O.w));
    };
    du_ = to_object(e.u_M);
    dw_ = to_object(e.w_M);
    // (widened by a micrometre: the rays are cast in single precision)
    for (const Eigen::Vector2d& q : slab_region) {
      region_box_.extend(q);
    }
    if (!region_box_.isEmpty()) {
      region_box_.min().array() -= 1e-6;
      region_box_.max().array() += 1e-6;
    }
  }

  std::vector<RaySample> samples;

  /// A point of the common plane (the environment cluster's coordinates) in the object
  /// cluster's plane coordinates.
  Eigen::Vector2d object_plane_point(const Eigen::Vector2d& p_E) const {
    return uw0_ + p_E.x() * du_ + p_E.y() * dw_;
  }

  // rays for samples [begin, end): down onto the environment, then up onto the object for the
  // samples whose object surface is not known (a cluster's own samples are on it) and whose
  // downward ray met the environment: every test asks of the object only where the
  // environment is (the support, the lift, the inclusion counts)
  void cast(size_t begin, size_t end) { cast_each(IndexRun{begin, end}); }

  // the same for the samples indexed by `ks`, in their order
  template <class Indices>
  void cast_each(const Indices& ks) {
    cast_down_each(ks);
    cast_up_each(ks);
  }

  // the downward half: where the environment cluster's raster decides, without a ray (the first
  // face down the common plane's normal, or none); else a ray
  template <class Indices>
  void cast_down_each(const Indices& ks) {
    const Eigen::Vector3d& n_E = e_.n_M;
    const double h = h_;
    down_.clear();
    for (const size_t k : ks) {
      RaySample& r = samples[k];
      const Eigen::Vector2d& p = r.p_E;
      const std::optional<RasterHit> known = env_raster_ ? env_raster_->down_hit(p) : std::nullopt;
      r.cast_down = !known;
      if (known) {
        classify_env(r, known->face, known->z);
      } else {
        down_.push_back(
            {(world_point(p) + h * n_E).cast<float>(), (-n_E).cast<float>(), float(2 * h)});
      }
    }
    down_hits_.resize(down_.size());
    env_.rays().intersect(down_, down_hits_);
    counter_ += int64_t(down_.size());
    size_t down = 0;
    for (const size_t k : ks) {
      RaySample& r = samples[k];
      if (r.cast_down) {
        const RayScene::BatchHit& dh = down_hits_[down++];
        classify_env(r, dh.face, h - double(dh.t));
      }
    }
  }

  /// Whether sample r, cast down, still needs its upward ray: it met the environment, the
  /// object's surface there is not known, and the object may be there.
  bool needs_up(const RaySample& r) const {
    return r.hit_env && !r.object_known && region_box_.contains(r.p_E);
  }

  // the upward half, for those of ks (cast down) that need it
  template <class Indices>
  void cast_up_each(const Indices& ks) {
    const Eigen::Vector3d& n_E = e_.n_M;
    const double h = h_;
    upward_.clear();
    for (const size_t k : ks) {
      RaySample& r = samples[k];
      r.cast_up = needs_up(r);
      if (r.cast_up) {
        upward_.push_back({(X_OW_ * (world_point(r.p_E) - h * n_E)).cast<float>(),
                           (X_OW_.linear() * n_E).cast<float>(), float(2 * h)});
      }
    }
    up_hits_.resize(upward_.size());
    object_.rays().intersect(upward_, up_hits_);
    counter_ += int64_t(upward_.size());
    size_t u = 0;
    for (const size_t k : ks) {
      RaySample& r = samples[k];
      if (r.cast_up) {
        const RayScene::BatchHit& uh = up_hits_[u++];
        classify_object(r, uh.face, -h + double(uh.t));
      }
    }
  }

 private:
  // a point of the common plane (the environment cluster's coordinates) in the world
  Eigen::Vector3d world_point(const Eigen::Vector2d& p) const {
    return e_.p_MC + p.x() * e_.u_M + p.y() * e_.w_M;
  }

  // what a sample's downward ray met (face -1: nothing) at height z: the environment cluster,
  // or a face coplanar with it
  void classify_env(RaySample& r, int32_t face, double z) const {
    if (face < 0) {
      return;
    }
    r.hit_env = true;
    r.z_env = z;
    r.on_env = env_.clusters().face_cluster[size_t(face)] == e_.id ||
               (std::abs(z) <= options_.coplanar_slab &&
                env_.face_normal(face).dot(e_.n_M) >= cos_coplanar_);
  }
  // what its upward ray met at height z: the object's cluster, or (on a hull facet) wherever the
  // object reaches its plane
  void classify_object(RaySample& r, int32_t face, double z) const {
    if (face < 0) {
      return;
    }
    r.hit_object = true;
    r.z_object = z;
    r.on_object =
        object_.clusters().face_cluster[size_t(face)] == o_.id ||
        (std::abs(z) <= options_.coplanar_slab &&
         (facet_ || (X_WO_.linear() * object_.face_normal(face)).dot(-e_.n_M) >= cos_coplanar_));
  }

  const PlacementModel& object_;
  const PlacementModel& env_;
  const Cluster& o_;
  const Cluster& e_;
  const bool facet_;
  const Eigen::Isometry3d X_WO_, X_OW_;
  const PlacementOptions& options_;
  const double h_, cos_coplanar_;
  const SupportRaster* env_raster_;
  Eigen::Vector2d uw0_, du_, dw_;  // the common plane's point (0, 0) and axes in plane_O's
  int64_t& counter_;
  std::vector<RayScene::Ray> down_, upward_;
  std::vector<RayScene::BatchHit> down_hits_, up_hits_;
  Eigen::AlignedBox2d region_box_;
};

// whether a rest (or a convex cluster's hang) of a candidate may stand, judged before any ray:
// its support lies within the object's surface near the common plane (`region`, slab_region),
// so a gravity line (meeting the plane at q_E, the CoG t above it) that misses that region's
// hull by the margin a rest needs, or by the tipping angle, cannot stand, whatever the rays find
// (`slack`, metres: the rounding between this bound and the rays')
bool may_stand(const std::vector<Eigen::Vector2d>& region, const Eigen::Vector2d& q_E, double t,
               const PlacementOptions& options, double slack) {
  // (the margin a rest needs first, stopping at the first edge too near; then the tipping
  // angle's, which needs the margin itself)
  if (!convex_polygon_margin_at_least(region, q_E, options.min_margin - 1e-9 - slack)) {
    return false;
  }
  if (t < 0) {
    return true;
  }
  const double bound = convex_polygon_margin(region, q_E) + slack;
  return !(bound < options.min_margin - 1e-9 || std::atan2(bound, t) < options.min_tip_angle);
}

// what the support test found: whether the candidate holds, resting or hanging, and its margin
struct SupportVerdict {
  bool holds = false;
  PlacementKind kind = PlacementKind::kRest;
  double margin = 0;
};

// stability from a candidate's ray samples, the object lifted to touch by `lift` (captured: the
// environment is a point cloud's mesh): the support, its settling and Algorithm 1 on its hull
// about q_E (the gravity line's point on the common plane, the CoG t above it), or a hook
SupportVerdict judge_support(const std::vector<RaySample>& samples, double lift, bool captured,
                             const Cluster& o, const InclusionRule& rule,
                             const std::function<bool()>& env_in_object, const Eigen::Vector2d& q_E,
                             double t, const PlacementOptions& options) {
  SupportVerdict verdict;
  // support: the samples on both clusters where the touching object meets the environment
  // (within the support tolerance of the largest overlap, or twice the environment's roughness
  // under the object: a scanned table's bumps), and their convex hull. A curved or faceted
  // cluster touches along its lowest part only and rolls when its CoG is not over that; a
  // cluster held off the support by other parts of the object does not touch at all
  double sum = 0, sum2 = 0;
  int64_t count = 0;
  for (const RaySample& r : samples) {
    if (r.on_env) {
      sum += r.z_env;
      sum2 += r.z_env * r.z_env;
      ++count;
    }
  }
  const double mean = count > 0 ? sum / double(count) : 0.0;
  const double roughness =
      count > 1 ? std::sqrt(std::max(0.0, sum2 / double(count) - mean * mean)) : 0.0;
  // (the roughness is noise only on a captured cloud; a modelled support's heights are its shape)
  const double tolerance =
      captured ? std::max(options.support_tolerance, 2.0 * roughness) : options.support_tolerance;
  // (on a captured support, measured from the 90th percentile of the overlaps, so that a single
  // spike of its noise does not stand for the whole contact; elsewhere from the largest)
  std::vector<double> gaps;
  for (const RaySample& r : samples) {
    if (r.on_env && r.on_object) {
      gaps.push_back(r.z_env - r.z_object);
    }
  }
  double contact = lift;
  if (captured && !gaps.empty()) {
    const size_t q = (gaps.size() * 9) / 10;
    std::nth_element(gaps.begin(), gaps.begin() + ptrdiff_t(std::min(q, gaps.size() - 1)),
                     gaps.end());
    contact = gaps[std::min(q, gaps.size() - 1)];
  }
  std::vector<size_t> touching;
  for (size_t k = 0; k < samples.size(); ++k) {
    const RaySample& r = samples[k];
    if (r.on_env && r.on_object && (!captured || r.z_env - r.z_object >= contact - tolerance)) {
      touching.push_back(k);
    }
  }
  if (touching.empty()) {
    return verdict;
  }

  // the object rocks onto its lowest touching points about the gravity line
  // (kernels/settle_support), by the overlap of object and support on a modelled support, by
  // the object's own shape alone on a captured one (whose noise the percentile above forgives):
  // a scanned base settles onto its rim, a curved patch onto its lowest strip
  std::vector<Eigen::Vector3d> depths;
  depths.reserve(touching.size());
  for (const size_t k : touching) {
    const RaySample& r = samples[k];
    depths.emplace_back(r.p_E.x(), r.p_E.y(), captured ? -r.z_object : r.z_env - r.z_object);
  }
  // (on a modelled support, the cluster must be what touches: other parts of the object held
  // lower elsewhere keep it off; evaluate's `held_off` bound settles the clear cases sooner)
  if (!captured) {
    double deepest = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& d : depths) {
      deepest = std::max(deepest, d.z());
    }
    if (deepest < lift - tolerance) {
      return verdict;
    }
  }
  const SettledSupport settled = settle_support(depths, q_E, tolerance, options.max_settle_tilt);
  std::vector<Eigen::Vector2d> support;
  for (const int32_t i : settled.points) {
    support.push_back(depths[size_t(i)].head<2>());
  }
  // (ray samples over an area: most lie inside, and are dropped before the sort)
  drop_inner_points(support);
  const std::vector<Eigen::Vector2d> hull = convex_hull_2d(std::move(support));

  // stability: the gravity line inside the support hull (Algorithm 1), the object settling by
  // at most max_settle_tilt; or hanging
  const double margin = convex_polygon_margin(hull, q_E);
  verdict.margin = margin;
  // a hang trusts the paper's rule (the object swings into balance) only when the object's
  // cluster can hook the support, not being CONVEX; a convex patch must hold like a rest does
  const PlacementKind kind = t < 0 ? PlacementKind::kHang : PlacementKind::kRest;
  verdict.kind = kind;
  // (and only when the environment's cluster lies within the object's: a handle around a bar,
  // not a small patch of a box's edge under a wide board)
  const bool hooks = kind == PlacementKind::kHang && o.convexity != Convexity::kConvex &&
                     (rule.env_in_object || (rule.either && env_in_object()));
  // (t: the CoG's height over the support along gravity; atan(margin / t) is the angle the
  // object must be tipped through to fall)
  const bool fragile =
      kind == PlacementKind::kRest && std::atan2(margin, t) < options.min_tip_angle;
  if (!hooks &&
      (margin < options.min_margin - 1e-9 || settled.tilt > options.max_settle_tilt || fragile)) {
    return verdict;
  }

  verdict.holds = true;
  return verdict;
}

// the last tests of a candidate that held up (the touching pose X_WO lifted by `lift` along the
// environment cluster's normal): reach (exact IK, or the map now and exact IK once collision
// has passed), collision (FCL at the pose lifted by lift_margin, and the parity test); `out`
// gets the test that rejects, or the placement
void finish(const PlacementModel& object, const PlacementModel& env, const Candidate& c,
            const Cluster& o, const Cluster& e, const Eigen::Isometry3d& X_WO, double lift,
            PlacementKind kind, double margin, const PlacementOptions& options,
            const Eigen::Isometry3d& X_OT, const Eigen::Vector3d& g_W, Outcome& out) {
  const Eigen::Vector3d& n_E = e.n_M;
  // reach: the arm holds the object at the touching pose and above it, by exact IK, or by the
  // map now and exact IK once every other test has passed
  Eigen::Isometry3d X_touch = X_WO;
  X_touch.translation() += lift * n_E;
  ReachResult reached;
  const bool by_map = options.reach && options.reach->map;
  if (by_map && !map_reaches(*options.reach, X_OT, X_touch, g_W)) {
    out.rejected_by = PlacementTest::kReach;
    out.reach.map_rejected = 1;
    return;
  }
  const auto exact_reach = [&] {
    reached = reach(*options.reach, X_OT, X_touch, g_W);
    (reached.reachable ? out.reach.ik_confirmed : out.reach.ik_rejected) = 1;
    if (!reached.reachable) {
      out.rejected_by = PlacementTest::kReach;
    }
    return reached.reachable;
  };
  if (options.reach && !by_map && !exact_reach()) {
    return;
  }

  // collision: the touching pose lifted by the margin
  if (meshes_collide_via_hull(
          object.collision(), object.hull_collision(),
          [&] {
            Eigen::Isometry3d X = X_WO;
            X.translation() += (lift + options.lift_margin) * n_E;
            return X;
          }(),
          env.collision(), Eigen::Isometry3d::Identity())) {
    out.rejected_by = PlacementTest::kCollision;
    return;
  }
  Eigen::Isometry3d X_WO_touch = X_WO;
  X_WO_touch.translation() += lift * n_E;
  Eigen::Isometry3d X_WO_lifted = X_WO_touch;
  X_WO_lifted.translation() += options.lift_margin * n_E;
  const Eigen::Vector3d p_WV = X_WO_lifted * object.model().mesh.V.row(0).transpose();
  if (env.inside_solid(p_WV)) {
    out.rejected_by = PlacementTest::kCollision;
    return;
  }
  if (by_map && !exact_reach()) {
    return;
  }

  out.feasible = true;
  Placement& p = out.placement;
  p.X_WO = X_WO_touch;
  p.object_cluster = object.is_hull_facet(o.id) ? -1 : o.id;
  p.hull_facet =
      object.is_hull_facet(o.id) ? o.id - int32_t(object.clusters().clusters.size()) : -1;
  p.env_cluster = e.id;
  p.kind = kind;
  p.at_click = c.at_click;
  p.yaw = c.yaw;
  p.margin = margin;
  p.click_distance = c.click_distance;
  p.q_reach = reached.q;
  p.q_preplace = reached.q_pre;
  p.reach_by_map = by_map;
  p.clearance = options.clearance ? mesh_distance_via_hull(
                                        object.collision(), object.hull_collision(), X_WO_lifted,
                                        env.clearance_mesh(e.id, kind == PlacementKind::kRest),
                                        Eigen::Isometry3d::Identity())
                                  : std::numeric_limits<double>::quiet_NaN();
}

Outcome evaluate(const PlacementModel& object, const PlacementModel& env, const Candidate& c,
                 const PlacementOptions& options, const Eigen::Vector3d& up_W,
                 const Eigen::Isometry3d& X_OT) {
  Outcome out;
  const Cluster& o = object.contact(c.object_cluster);
  const Cluster& e = env.clusters().clusters[size_t(c.env_cluster)];
  const Eigen::Vector3d& n_E = e.n_M;

  // convexity (Theorem 1)
  if (!applicable(o.convexity, e.convexity)) {
    out.rejected_by = PlacementTest::kConvexity;
    return out;
  }

  // the support must face up within the friction cone
  const double cos_slope = n_E.dot(up_W);
  if (!(cos_slope > 0) ||
      std::sqrt(std::max(0.0, 1.0 - cos_slope * cos_slope)) > options.friction * cos_slope) {
    out.rejected_by = PlacementTest::kStability;
    return out;
  }

  const Eigen::Isometry3d X_WO = candidate_pose(o, n_E, c);
  const InclusionRule rule = inclusion_rule(o.convexity, e.convexity, options.full_support);

  // where the gravity line through the CoG meets the common plane (behind it: hanging), in the
  // environment cluster's coordinates
  const Eigen::Vector3d g_W = -up_W;
  const Eigen::Vector3d p_WG = X_WO * object.model().centroid();
  const double t = (c.p_WT - p_WG).dot(n_E) / g_W.dot(n_E);
  const Eigen::Vector3d d_Q = p_WG + t * g_W - e.p_MC;
  const Eigen::Vector2d q_E(d_Q.dot(e.u_M), d_Q.dot(e.w_M));

  // stability, bounded before any ray (a hook is judged later): the support lies within the
  // object's surface near the common plane and within the environment's surface that counts
  // as its cluster's
  const PlaneToEnv to_env(object.plane(c.object_cluster), e, X_WO);
  const std::vector<Eigen::Vector2d> region =
      slab_region(object, c.object_cluster, to_env, options.ray_window);
  if (options.stability_bound && (t >= 0 || o.convexity == Convexity::kConvex)) {
    const std::vector<Eigen::Vector2d>* env_region = env.coplanar_hull(
        e.id, options.ray_window, options.coplanar_slab, std::cos(options.coplanar_angle));
    // (the environment's rays start metres from its origin, in single precision: a looser slack)
    if (!may_stand(region, q_E, t, options, 1e-6) ||
        (env_region != nullptr && !may_stand(*env_region, q_E, t, options, 1e-5))) {
      out.rejected_by = PlacementTest::kStability;
      return out;
    }
  }

  // the object cluster's samples on the common plane, in the environment cluster's coordinates
  const bool facet = object.is_hull_facet(c.object_cluster);
  CandidateRays rays(object, env, o, e, facet, X_WO, options, region, out.rays);
  std::vector<RaySample>& samples = rays.samples;
  const std::vector<SurfaceSample>& object_samples = object.samples(c.object_cluster);
  samples.reserve(object_samples.size() + 256);
  double sample_offset = 0;  // the samples' farthest offset beyond the cluster's plane
  for (const SurfaceSample& s : object_samples) {
    sample_offset = std::max(sample_offset, s.offset);
    RaySample r;
    r.p_E = to_env(s.uw);
    r.from_object = true;
    // a cluster's samples are on the object; a hull facet's span gaps between the parts of the
    // object that touch its plane, so an upward ray finds where the object really is
    r.object_known = !facet;
    r.hit_object = r.object_known;
    r.on_object = r.object_known;
    r.z_object = -s.offset;
    samples.push_back(r);
  }
  const size_t n_object = samples.size();
  if (n_object == 0) {
    out.rejected_by = PlacementTest::kInclusion;
    return out;
  }

  const double allowed_misses = options.inclusion_tolerance * double(n_object);

  // the object's samples, 32 at a time (boundary vertices lead, and miss first): a strict
  // CV ⊂ CC or CV ⊂ NC ends as soon as too many have missed (false). First, unless the
  // environment must lie within the object (CC ⊃ CV, NC ⊃ CV): then the environment grid below
  // decides inclusion alone, sooner, and the object's samples wait for the lift
  int64_t object_misses = 0;
  const auto cast_object_samples = [&] {
    for (size_t begin = 0; begin < n_object; begin += 32) {
      const size_t end = std::min(n_object, begin + 32);
      rays.cast(begin, end);
      for (size_t k = begin; k < end; ++k) {
        object_misses += samples[k].on_env ? 0 : 1;
      }
      if (rule.object_in_env && double(object_misses) > allowed_misses) {
        return false;
      }
    }
    return true;
  };
  const bool env_first = rule.env_in_object;
  if (!env_first && !cast_object_samples()) {
    out.rejected_by = PlacementTest::kInclusion;
    return out;
  }
  // (unused when the environment goes first: its rule asks nothing of the object's samples)
  const bool object_included = double(object_misses) <= allowed_misses;

  // the object's footprint in the environment cluster's rectangle axes
  const Rectangle2d& rect = e.rectangle;
  const bool long_first = rect.size.x() >= rect.size.y();
  const Eigen::Vector2d A = long_first ? rect.axis : Eigen::Vector2d(-rect.axis.y(), rect.axis.x());
  const Eigen::Vector2d B(-A.y(), A.x());
  const double half_a = 0.5 * (long_first ? rect.size.x() : rect.size.y());
  const double half_b = 0.5 * (long_first ? rect.size.y() : rect.size.x());
  double a_lo = std::numeric_limits<double>::infinity(), a_hi = -a_lo, b_lo = a_lo, b_hi = -a_lo;
  for (size_t k = 0; k < n_object; ++k) {
    const Eigen::Vector2d q = samples[k].p_E - rect.center;
    a_lo = std::min(a_lo, q.dot(A));
    a_hi = std::max(a_hi, q.dot(A));
    b_lo = std::min(b_lo, q.dot(B));
    b_hi = std::max(b_hi, q.dot(B));
  }

  // the point at (a, b) along the environment cluster's rectangle axes, and a sample there
  const auto env_point = [&](double a, double b) -> Eigen::Vector2d {
    return rect.center + a * A + b * B;
  };
  const auto env_sample = [&](double a, double b) {
    RaySample r;
    r.p_E = env_point(a, b);
    r.from_object = false;
    r.object_known = false;
    return r;
  };
  const auto add_env_sample = [&](double a, double b) { samples.push_back(env_sample(a, b)); };

  // the middle of the object's footprint along the environment's long axis
  const double mid_lo = a_lo + 0.1 * (a_hi - a_lo), mid_hi = a_hi - 0.1 * (a_hi - a_lo);

  // the environment grid, where the object's samples do not settle it: CV-CV (the overlap is the
  // support) and where the environment must lie within the object. Inside the environment
  // cluster's rectangle, over the object's footprint; across the whole width when the
  // environment must lie within the object
  const bool env_side = rule.env_in_object || (rule.either && !object_included);
  // (CV-CV needs it only where the object's samples overhang: else they are the support)
  const bool cv_cv = !rule.object_in_env && !rule.env_in_object && !rule.either;
  if (env_side || (cv_cv && object_misses > 0)) {
    const double spacing = std::max(std::min(a_hi - a_lo, b_hi - b_lo) / 12.0, 5e-4);
    const double ga_lo = std::max(a_lo, -half_a), ga_hi = std::min(a_hi, half_a);
    const double gb_lo = env_side ? -half_b : std::max(b_lo, -half_b);
    const double gb_hi = env_side ? half_b : std::min(b_hi, half_b);
    if (ga_lo <= ga_hi && gb_lo <= gb_hi) {
      const int na = std::clamp(grid_cells(ga_hi - ga_lo, spacing) + 1, 2, 16);
      const int nb = std::clamp(grid_cells(gb_hi - gb_lo, spacing) + 1, 2, 24);
      // nodes [from, to) of the grid, a hair inside the range ends: node k in column k / na,
      // the columns from the outside in (0, nb-1, 1, ...), row k % na (the rows' and the
      // columns' places worked out once)
      const size_t n_nodes = size_t(na) * size_t(nb);
      const std::vector<double> row_a = cell_centres(ga_lo, ga_hi, na),
                                column_b = cell_centres(gb_lo, gb_hi, nb);
      const auto add_nodes = [&](size_t from, size_t to) {
        for (size_t k = from; k < to; ++k) {
          const int jj = int(k / size_t(na)), i = int(k % size_t(na));
          const int j = jj % 2 == 0 ? jj / 2 : nb - 1 - jj / 2;
          add_env_sample(row_a[size_t(i)], column_b[size_t(j)]);
        }
      };
      if (!env_side) {
        add_nodes(0, n_nodes);
        rays.cast(n_object, samples.size());
      } else {
        // farthest across first (the columns' order), where a too-wide environment shows; 32
        // at a time, each batch's nodes placed when it is cast, ending once more have missed
        // than the tolerance allows of all of them. The misses only add up, so their order
        // cannot change the answer: a node the object cannot reach counts as soon as it is cast
        // down, and the upward rays of the others wait until those have not settled it
        const double allowed = options.inclusion_tolerance * double(n_nodes);
        int64_t misses = 0;
        const auto missed = [&](size_t k) {
          const double a = (samples[k].p_E - rect.center).dot(A);
          return samples[k].on_env && !samples[k].on_object && a >= mid_lo && a <= mid_hi;
        };
        std::vector<size_t> waiting;  // nodes cast down whose upward rays wait
        for (size_t begin = n_object; begin < n_object + n_nodes; begin += 32) {
          const size_t end = std::min(n_object + n_nodes, begin + 32);
          add_nodes(begin - n_object, end - n_object);
          rays.cast_down_each(IndexRun{begin, end});
          for (size_t k = begin; k < end; ++k) {
            if (rays.needs_up(samples[k])) {
              waiting.push_back(k);
            } else {
              misses += missed(k);
            }
          }
          if (double(misses) > allowed) {
            out.rejected_by = PlacementTest::kInclusion;
            return out;
          }
        }
        for (size_t begin = 0; begin < waiting.size(); begin += 32) {
          const std::span<const size_t> batch = std::span<const size_t>(waiting).subspan(
              begin, std::min<size_t>(32, waiting.size() - begin));
          rays.cast_up_each(batch);
          for (const size_t k : batch) {
            misses += missed(k);
          }
          if (double(misses) > allowed) {
            out.rejected_by = PlacementTest::kInclusion;
            return out;
          }
        }
      }
    }
  }

  if (env_first) {
    cast_object_samples();
  }

  // inclusion (Theorem 2): the environment within the object across the middle of the
  // object's footprint along its long axis (up to inclusion_tolerance may miss: dropouts and
  // bumps of captured surfaces)
  auto env_in_object = [&] {
    int64_t tested = 0, missed = 0;
    for (size_t k = n_object; k < samples.size(); ++k) {
      const RaySample& r = samples[k];
      const double a = (r.p_E - rect.center).dot(A);
      if (r.on_env && a >= mid_lo && a <= mid_hi) {
        ++tested;
        missed += r.on_object ? 0 : 1;
      }
    }
    return tested > 0 && double(missed) <= options.inclusion_tolerance * double(tested);
  };
  const bool included = (rule.object_in_env ? object_included : true) &&
                        (rule.env_in_object ? env_in_object() : true) &&
                        (rule.either ? object_included || env_in_object() : true);
  if (!included) {
    out.rejected_by = PlacementTest::kInclusion;
    return out;
  }

  // held off: on a modelled support, judge_support rejects a candidate whose touching samples
  // (on both clusters) all overlap less than the lift by more than the support tolerance. A
  // touching sample's environment height is at most the environment cluster's outward extent
  // or the coplanar slab, its object depth at most the object cluster's (or its samples') or the
  // slab: a lift beyond both and the tolerance (and the rays' single-precision rounding) settles
  // that verdict without the rest of the rays
  const double deepest_touch =
      std::max(env.outward_extent(e.id), options.coplanar_slab) +
      std::max({object.outward_extent(c.object_cluster), sample_offset, options.coplanar_slab});
  const auto held_off = [&](double lift) {
    constexpr double kRounding = 1e-5;  // metres
    return options.held_off_bound && !env.model().from_cloud &&
           lift > deepest_touch + options.support_tolerance + kRounding;
  };

  // the touching lift: the largest overlap of object over environment wherever both rays met
  // a surface, on the samples so far and on a coarser grid over the whole object's footprint
  // within the environment cluster's rectangle (a curved handle dips lower beside its own
  // cluster and meets a bar there)
  double lift = -std::numeric_limits<double>::infinity();
  for (const RaySample& r : samples) {
    if (r.hit_env && r.hit_object) {
      lift = std::max(lift, r.z_env - r.z_object);
    }
  }
  if (held_off(lift)) {
    out.rejected_by = PlacementTest::kStability;
    return out;
  }
  {
    const Eigen::AlignedBox3d& box_O = object.bounds();
    double fa_lo = std::numeric_limits<double>::infinity(), fa_hi = -fa_lo, fb_lo = fa_lo,
           fb_hi = -fa_lo;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d d = X_WO * box_O.corner(Eigen::AlignedBox3d::CornerType(k)) - e.p_MC;
      const Eigen::Vector2d q = Eigen::Vector2d(d.dot(e.u_M), d.dot(e.w_M)) - rect.center;
      fa_lo = std::min(fa_lo, q.dot(A));
      fa_hi = std::max(fa_hi, q.dot(A));
      fb_lo = std::min(fb_lo, q.dot(B));
      fb_hi = std::max(fb_hi, q.dot(B));
    }
    fa_lo = std::max(fa_lo, -half_a);
    fa_hi = std::min(fa_hi, half_a);
    fb_lo = std::max(fb_lo, -half_b);
    fb_hi = std::min(fb_hi, half_b);
    if (fa_lo <= fa_hi && fb_lo <= fb_hi) {
      // about 256 nodes, square cells of at least 1 mm: a thin bar gets a long row of them
      const double ra = fa_hi - fa_lo, rb = fb_hi - fb_lo;
      const double spacing = std::max({std::sqrt(ra * rb / 256.0), std::max(ra, rb) / 128.0, 1e-3});
      const int na = std::clamp(grid_cells(ra, spacing) + 1, 2, 129);
      const int nb = std::clamp(grid_cells(rb, spacing) + 1, 2, 129);
      // the nodes over the object's surface deeper than twice the coplanar slab beyond its
      // cluster's plane (the band mask, in the object cluster's plane coordinates: an affine map
      // of the environment cluster's): there a part of the object that holds it off shows.
      // Those are cast first (level 0), then the rest coarse to fine (every 4th node each way,
      // then every 2nd, then the others): once the lift shows the candidate held off, no more
      // rays (without the bound, all at once in the nodes' order). The nodes placed a hair
      // inside the range ends, in rows of i
      const BandMask* band =
          options.held_off_bound
              ? object.band_mask(c.object_cluster, 2 * options.coplanar_slab, options.ray_window)
              : nullptr;
      const bool banded = band != nullptr && band->marked_cells() > 0;
      const int levels = options.held_off_bound ? 4 : 1;
      const std::vector<double> node_a = cell_centres(fa_lo, fa_hi, na),
                                node_b = cell_centres(fb_lo, fb_hi, nb);
      // the sample at node `node` (row node / nb, column node % nb): added, or made at a place
      const auto node_sample = [&](size_t node) {
        return env_sample(node_a[node / size_t(nb)], node_b[node % size_t(nb)]);
      };
      const auto add_node = [&](size_t node) { samples.push_back(node_sample(node)); };
      const auto add_node_at = [&](size_t k, size_t node) { samples[k] = node_sample(node); };
      // each node's level, before any node is made. The band's grid coordinates are affine in
      // the node's (a, b): a row's start, then a step a node (the levels only order the rays:
      // any levels give the same answer)
      const size_t n_nodes = size_t(na) * size_t(nb);
      std::vector<uint8_t> level_of(n_nodes);
      std::array<size_t, 5> level_start{};  // (counts first, then where each level starts)
      Eigen::Vector2d g_0 = Eigen::Vector2d::Zero(), g_a = g_0, g_b = g_0;
      if (banded) {
        const auto band_point = [&](double a, double b) {
          return band->grid_point(rays.object_plane_point(env_point(a, b)));
        };
        g_0 = band_point(0, 0);
        g_a = band_point(1, 0) - g_0;
        g_b = band_point(0, 1) - g_0;
      }
      for (int i = 0; i < na; ++i) {
        const Eigen::Vector2d g_i = g_0 + node_a[size_t(i)] * g_a;
        for (int j = 0; j < nb; ++j) {
          const bool deep =
              levels == 1 || (banded && band->marked_at(g_i + node_b[size_t(j)] * g_b));
          const int level = deep                       ? 0
                            : i % 4 == 0 && j % 4 == 0 ? 1
                            : i % 2 == 0 && j % 2 == 0 ? 2
                                                       : 3;
          level_of[size_t(i) * size_t(nb) + size_t(j)] = uint8_t(level);
          ++level_start[size_t(level) + 1];
        }
      }
      for (size_t l = 1; l < level_start.size(); ++l) {
        level_start[l] += level_start[l - 1];
      }
      const size_t n_level0 = level_start[1];
      // the lift raised by the samples just cast
      const auto raise_lift = [&](std::span<const size_t> cast) {
        for (const size_t k : cast) {
          if (samples[k].hit_env && samples[k].hit_object) {
            lift = std::max(lift, samples[k].z_env - samples[k].z_object);
          }
        }
      };
      // level 0 first, its nodes (in node order) made and cast alone: a candidate they show
      // held off (most held off are) never makes the others
      const size_t first = samples.size();
      for (size_t node = 0; node < n_nodes; ++node) {
        if (level_of[node] == 0) {
          add_node(node);
        }
      }
      std::vector<size_t> cast(n_level0);
      std::iota(cast.begin(), cast.end(), first);
      rays.cast_each(std::span<const size_t>(cast));
      raise_lift(cast);
      if (held_off(lift)) {
        out.rejected_by = PlacementTest::kStability;
        return out;
      }
      if (levels > 1) {
        // then every node in node order, in place: from the last node back, level 0's moved
        // up to their places (each lies at or before its own, behind every one not yet moved)
        // and the others made there
        samples.resize(first + n_nodes);
        for (size_t node = n_nodes, z = n_level0; node-- > 0;) {
          if (level_of[node] == 0) {
            samples[first + node] = samples[first + --z];
          } else {
            add_node_at(first + node, node);
          }
        }
        // and the other levels cast in turn, each in node order
        cast.resize(n_nodes);
        {
          std::array<size_t, 4> next{level_start[0], level_start[1], level_start[2],
                                     level_start[3]};
          for (size_t node = 0; node < n_nodes; ++node) {
            cast[next[level_of[node]]++] = first + node;
          }
        }
        for (int level = 1; level < levels; ++level) {
          const std::span<const size_t> batch = std::span<const size_t>(cast).subspan(
              level_start[size_t(level)],
              level_start[size_t(level) + 1] - level_start[size_t(level)]);
          rays.cast_each(batch);
          raise_lift(batch);
          if (held_off(lift)) {
            out.rejected_by = PlacementTest::kStability;
            return out;
          }
        }
      }
    }
  }

  // stability on the samples where the touching object meets the environment
  const SupportVerdict support =
      judge_support(samples, lift, env.model().from_cloud, o, rule, env_in_object, q_E, t, options);
  if (!support.holds) {
    out.rejected_by = PlacementTest::kStability;
    return out;
  }

  // reach and collision at the touching pose; the placement when both pass
  finish(object, env, c, o, e, X_WO, lift, support.kind, support.margin, options, X_OT, g_W, out);
  return out;
}

}  // namespace

// the memo's entries: (environment cluster, object contact, yaw) of a candidate aimed at the
// environment cluster's CoG, to its test and reach answers, and its placement when feasible
struct PlacementMemo::Impl {
  struct Entry {
    PlacementTest rejected_by = PlacementTest::kConvexity;
    bool feasible = false;
    int32_t placement = -1;  // into placements when feasible
    int32_t map_rejected = 0, ik_rejected = 0, ik_confirmed = 0;
  };
  struct Key {
    int32_t env_cluster, object_contact, yaw_index;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      return std::hash<uint64_t>()((uint64_t(uint32_t(k.env_cluster)) << 32) ^
                                   (uint64_t(uint32_t(k.object_contact)) << 8) ^
                                   uint64_t(uint32_t(k.yaw_index)));
    }
  };
  mutable std::mutex mutex;
  std::unordered_map<Key, Entry, KeyHash> entries;
  std::vector<Placement> placements;
};

PlacementMemo::PlacementMemo() : impl_(std::make_unique<Impl>()) {}
PlacementMemo::~PlacementMemo() = default;

size_t PlacementMemo::size() const {
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->entries.size();
}

namespace {

std::string format_point(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

std::string format_number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

namespace {

// the object's contact candidates: the clusters under the given contact points, else every
// contact cluster and every hull facet of at least min_facet_ratio of the largest cluster's area
std::vector<int32_t> contact_candidates(const PlacementModel& object,
                                        const PlacementOptions& options) {
  std::vector<int32_t> contacts;
  // under the given points
  if (!options.contact_points_O.empty()) {
    for (const Eigen::Vector3d& p_O : options.contact_points_O) {
      const RayScene::Closest hit = object.rays().closest_point(p_O, options.contact_tolerance);
      if (hit.face < 0) {
        throw InputError(object.model().source, "the contact point " + format_point(p_O) +
                                                    " is farther than " +
                                                    format_number(options.contact_tolerance) +
                                                    " m from the object's surface");
      }
      contacts.push_back(object.clusters().face_cluster[size_t(hit.face)]);
    }
    std::sort(contacts.begin(), contacts.end());
    contacts.erase(std::unique(contacts.begin(), contacts.end()), contacts.end());
    return contacts;
  }
  // or all large enough ones
  for (const Cluster& k : object.clusters().clusters) {
    if (k.contact) {
      contacts.push_back(k.id);
    }
  }
  const double min_facet_area = options.min_facet_ratio * object.largest_cluster_area();
  for (const Cluster& k : object.hull_facets()) {
    if (k.area >= min_facet_area) {
      contacts.push_back(k.id);
    }
  }
  return contacts;
}

}  // namespace

PlacementResult place(const PlacementModel& object, const PlacementModel& env,
                      const Eigen::Vector3d& p_WClick, const PlacementOptions& options,
                      PlacementMemo* memo) {
  const auto start = std::chrono::steady_clock::now();
  PlacementResult result;
  if (options.yaw_steps < 1) {
    throw std::invalid_argument("yaw steps must be at least 1");
  }
  if (!(options.gravity_W.norm() > 0) || !options.gravity_W.allFinite()) {
    throw std::invalid_argument("gravity must be a non-zero, finite vector");
  }
  const Eigen::Vector3d up_W = -options.gravity_W.normalized();
  // the grasp the reach test holds the object by, once per query
  const Eigen::Isometry3d X_OT =
      options.reach && options.reach->X_OT
          ? *options.reach->X_OT
          : (options.reach ? top_grasp(object.model()) : Eigen::Isometry3d::Identity());
  const std::vector<Cluster>& env_clusters = env.clusters().clusters;

  // the environment's surface at the click, and its cluster
  if (!p_WClick.allFinite()) {
    throw InputError(env.model().source, "the click " + format_point(p_WClick) + " is not finite");
  }
  const RayScene::Closest at = env.rays().closest_point(p_WClick, options.click_tolerance);
  if (at.face < 0) {
    throw InputError(env.model().source, "the click " + format_point(p_WClick) +
                                             " is farther than " +
                                             format_number(options.click_tolerance) +
                                             " m from the environment's surface");
  }
  result.p_WK = at.p;
  result.click_cluster = env.clusters().face_cluster[size_t(at.face)];
  result.env_clusters.push_back(result.click_cluster);
  // and the clusters near it: distance to the cluster's plane and hull
  if (options.click_radius > 0) {
    for (const Cluster& k : env_clusters) {
      if (k.id == result.click_cluster || !k.contact) {
        continue;
      }
      const Eigen::Vector3d d = p_WClick - k.p_MC;
      const double off = d.dot(k.n_M);
      if (std::abs(off) > options.click_radius) {
        continue;  // (farther from the plane alone)
      }
      const double in_plane = std::max(
          0.0, -convex_polygon_margin(k.hull, Eigen::Vector2d(d.dot(k.u_M), d.dot(k.w_M))));
      if (std::hypot(off, in_plane) <= options.click_radius) {
        result.env_clusters.push_back(k.id);
      }
    }
  }

  // the object's contact clusters
  result.object_clusters = contact_candidates(object, options);

  // the object's clusters larger first, ties by id: the candidates of one environment cluster
  // and target then come in rank order already
  std::vector<int32_t> ranked_objects = result.object_clusters;
  std::sort(ranked_objects.begin(), ranked_objects.end(), [&](int32_t a, int32_t b) {
    const double area_a = object.contact(a).area, area_b = object.contact(b).area;
    return area_a != area_b ? area_a > area_b : a < b;
  });

  // candidates: each pair, the object cluster's CoG on the projected click and (unless
  // click_only) on the ECoG, turned about the normal in yaw_steps
  std::vector<Candidate> candidates;
  for (const int32_t e : result.env_clusters) {
    const Cluster& ke = env_clusters[size_t(e)];
    const Eigen::Vector3d p_WClickOnPlane = p_WClick - (p_WClick - ke.p_MC).dot(ke.n_M) * ke.n_M;
    std::vector<std::pair<bool, Eigen::Vector3d>> targets = {{true, p_WClickOnPlane}};
    if (!options.click_only && (ke.p_MC - p_WClickOnPlane).norm() > 1e-9) {
      targets.emplace_back(false, ke.p_MC);
    }
    for (const int32_t o : ranked_objects) {
      for (const auto& [at_click, p_WT] : targets) {
        for (int k = 0; k < options.yaw_steps; ++k) {
          candidates.push_back({o, e, at_click, k, 2 * std::numbers::pi * k / options.yaw_steps,
                                p_WT, (p_WT - p_WClick).norm(), object.contact(o).area});
        }
      }
    }
  }
  result.candidates = int64_t(candidates.size());

  // rank order before testing: click-coincident first, nearest the click, larger object
  // clusters, then by ids for a deterministic order (a heatmap's query, at the click on one
  // cluster, has them in that order already: then no sort)
  const auto rank_before = [](const Candidate& a, const Candidate& b) {
    if (a.at_click != b.at_click) {
      return a.at_click;
    }
    if (a.click_distance != b.click_distance) {
      return a.click_distance < b.click_distance;
    }
    if (a.object_area != b.object_area) {
      return a.object_area > b.object_area;
    }
    return std::tie(a.env_cluster, a.object_cluster, a.yaw_index) <
           std::tie(b.env_cluster, b.object_cluster, b.yaw_index);
  };
  if (!std::is_sorted(candidates.begin(), candidates.end(), rank_before)) {
    std::stable_sort(candidates.begin(), candidates.end(), rank_before);
  }

  // the tests, in rank order: the first feasible one ends the search; with `all`, every
  // candidate on the thread pool, the outcomes gathered in rank order (the same answer for any
  // number of threads)
  // a candidate's outcome: from the memo for one aimed at the environment cluster's CoG (its
  // click distance this query's), else tested (and kept in the memo when so aimed)
  const auto outcome_of = [&](const Candidate& c) {
    if (memo == nullptr || c.at_click) {
      return evaluate(object, env, c, options, up_W, X_OT);
    }
    using Entry = PlacementMemo::Impl::Entry;
    PlacementMemo::Impl& m = *memo->impl_;
    const PlacementMemo::Impl::Key key{c.env_cluster, c.object_cluster, c.yaw_index};
    {
      const std::lock_guard<std::mutex> lock(m.mutex);
      const auto it = m.entries.find(key);
      if (it != m.entries.end()) {
        const Entry& entry = it->second;
        Outcome out;
        out.feasible = entry.feasible;
        out.rejected_by = entry.rejected_by;
        out.reach = {entry.map_rejected, entry.ik_rejected, entry.ik_confirmed};
        if (entry.feasible) {
          out.placement = m.placements[size_t(entry.placement)];
          out.placement.click_distance = c.click_distance;
        }
        return out;
      }
    }
    const Outcome out = evaluate(object, env, c, options, up_W, X_OT);
    Entry entry{out.rejected_by,
                out.feasible,
                -1,
                int32_t(out.reach.map_rejected),
                int32_t(out.reach.ik_rejected),
                int32_t(out.reach.ik_confirmed)};
    const std::lock_guard<std::mutex> lock(m.mutex);
    if (out.feasible) {
      entry.placement = int32_t(m.placements.size());
      m.placements.push_back(out.placement);
    }
    m.entries.emplace(key, entry);
    return out;
  };
  auto gather = [&](const Outcome& outcome) {
    ++result.evaluated;
    result.rays += outcome.rays;
    result.reach.map_rejected += outcome.reach.map_rejected;
    result.reach.ik_rejected += outcome.reach.ik_rejected;
    result.reach.ik_confirmed += outcome.reach.ik_confirmed;
    if (outcome.feasible) {
      result.placements.push_back(outcome.placement);
    } else {
      ++result.rejected[size_t(outcome.rejected_by)];
    }
  };
  // (with a time limit: checked before each candidate, the query thrown out once past it)
  const auto deadline =
      start +
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(options.time_limit_s > 0 ? options.time_limit_s : 0.0));
  std::atomic<int64_t> tested{0};
  std::atomic<bool> late{false};
  const auto past_limit = [&] {
    if (options.time_limit_s > 0 && std::chrono::steady_clock::now() > deadline) {
      late.store(true);
    }
    return late.load();
  };
  const auto timed_out = [&] {
    return QueryTimeout("timed out: the query ran past its " + format_number(options.time_limit_s) +
                        " s limit after " + std::to_string(tested.load()) + " of " +
                        std::to_string(candidates.size()) + " candidates");
  };
  if (options.all) {
    std::vector<Outcome> outcomes(candidates.size());
    parallel_for_ranges(size_t(0), candidates.size(), size_t(16),
                        [&](const IndexRange<size_t>& range) {
                          for (size_t k = range.begin(); k != range.end(); ++k) {
                            if (past_limit()) {
                              return;
                            }
                            outcomes[k] = outcome_of(candidates[k]);
                            ++tested;
                          }
                        });
    if (late.load()) {
      throw timed_out();
    }
    for (const Outcome& outcome : outcomes) {
      gather(outcome);
    }
  } else {
    for (const Candidate& c : candidates) {
      if (past_limit()) {
        throw timed_out();
      }
      const Outcome outcome = outcome_of(c);
      ++tested;
      gather(outcome);
      if (outcome.feasible) {
        break;
      }
    }
  }

  // final ranking: click-coincident, nearest the click, widest margin, most clearance
  std::stable_sort(result.placements.begin(), result.placements.end(),
                   [](const Placement& a, const Placement& b) {
                     if (a.at_click != b.at_click) {
                       return a.at_click;
                     }
                     if (std::abs(a.click_distance - b.click_distance) > 1e-9) {
                       return a.click_distance < b.click_distance;
                     }
                     if (std::abs(a.margin - b.margin) > 1e-9) {
                       return a.margin > b.margin;
                     }
                     return a.clearance > b.clearance + 1e-9;
                   });

  // why nothing was found
  if (result.placements.empty()) {
    std::ostringstream why;
    if (result.object_clusters.empty()) {
      why << "the object has no contact cluster";
    } else {
      why << "no candidate passed: ";
      // (the reach test only when there is a robot)
      bool first = true;
      for (int t = 0; t < kPlacementTests; ++t) {
        if (PlacementTest(t) == PlacementTest::kReach && !options.reach) {
          continue;
        }
        why << (first ? "" : ", ") << result.rejected[size_t(t)] << " rejected by "
            << placement_test_name(PlacementTest(t));
        first = false;
      }
    }
    result.note = why.str();
  }
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace plinth
