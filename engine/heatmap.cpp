// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/heatmap.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <sstream>

#include "engine/error.h"
#include "engine/result_store.h"
#include "kernels/parallel_for.h"

namespace plinth {
namespace {

constexpr double kLevelMerge = 0.02;    // levels this close are one, metres
constexpr double kLevelSnap = 0.03;     // --level finds a level this close, metres
constexpr double kLevelDepth = 0.02;    // a level's view keeps surfaces this far below it
constexpr double kLevelMinArea = 0.01;  // a supporting level holds at least this, m²
constexpr double kLevelSlope = 30.0 * 3.14159265358979323846 / 180.0;
constexpr int kMaxPassedFaces = 64;  // faces a view ray passes through before giving up

// a temporary store's path, removed with its WAL files when the scope ends
struct TemporaryStore {
  std::filesystem::path path;
  TemporaryStore() {
    static std::atomic<int> counter{0};
    path =
        std::filesystem::temp_directory_path() /
        ("plinth-heatmap-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".db");
  }
  ~TemporaryStore() { remove_store(path); }
  TemporaryStore(const TemporaryStore&) = delete;
  TemporaryStore& operator=(const TemporaryStore&) = delete;
};

}  // namespace

CellVerdict job_verdict(const JobRow& row) {
  if (row.has_best) {
    return CellVerdict::kNone;
  }
  for (int t = kPlacementTests - 1; t >= 0; --t) {
    if (row.rejected[size_t(t)] == 0) {
      continue;
    }
    switch (PlacementTest(t)) {
      case PlacementTest::kCollision:
        return CellVerdict::kCollision;
      case PlacementTest::kReach:
        return CellVerdict::kReach;
      case PlacementTest::kStability:
        return CellVerdict::kStability;
      default:
        return CellVerdict::kInclusion;
    }
  }
  return CellVerdict::kInclusion;
}

const char* heatmap_value_name(HeatmapValue v) {
  return v == HeatmapValue::kMargin ? "margin" : "yaws";
}

const char* cell_verdict_name(CellVerdict v) {
  static const char* const names[] = {"none",  "inclusion", "stability",
                                      "reach", "collision", "no_surface"};
  return names[int(v)];
}

ViewHit view_hit(const PlacementModel& env, const TopView& view, double u, double v) {
  ViewHit out;
  const Eigen::Vector3d origin = u * view.e1_W + v * view.e2_W + view.cut * view.up_W;
  // down from the cut, through faces seen from behind, to the first one facing up
  double t0 = 0;
  for (int k = 0; k < kMaxPassedFaces; ++k) {
    const RayScene::Hit hit = env.rays().intersect(origin - t0 * view.up_W, -view.up_W);
    if (hit.face < 0) {
      return out;
    }
    const double t = t0 + hit.t;
    if (hit.n.dot(view.up_W) > 1e-6) {
      out.face = hit.face;
      out.p_W = origin - t * view.up_W;
      out.n_W = hit.n;
      return out;
    }
    t0 = t + 1e-6;
  }
  return out;
}

std::vector<double> supporting_levels(const PlacementModel& env, const Eigen::Vector3d& gravity_W,
                                      double max_slope, double min_area) {
  const Eigen::Vector3d up = -gravity_W.normalized();
  // the upward contact clusters, largest first
  std::vector<std::pair<double, double>> found;  // (area, height)
  for (const Cluster& k : env.clusters().clusters) {
    if (k.contact && k.area >= min_area && k.n_M.dot(up) >= std::cos(max_slope)) {
      found.emplace_back(k.area, k.p_MC.dot(up));
    }
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a > b; });
  // each a level unless a larger one lies within the merge distance
  std::vector<double> levels;
  for (const auto& [area, height] : found) {
    const bool near = std::any_of(levels.begin(), levels.end(),
                                  [h = height](double l) { return std::abs(l - h) < kLevelMerge; });
    if (!near) {
      levels.push_back(height);
    }
  }
  std::sort(levels.begin(), levels.end());
  return levels;
}

TopView top_view(const PlacementModel& env, const Eigen::Vector3d& gravity_W,
                 std::optional<double> level) {
  if (!(gravity_W.norm() > 0) || !gravity_W.allFinite()) {
    throw std::invalid_argument("gravity must be a non-zero, finite vector");
  }
  // the frame a grid of clicks has: up against gravity, two axes across it
  TopView view;
  const GravityFrame frame = gravity_frame(gravity_W);
  view.e1_W = frame.e1;
  view.e2_W = frame.e2;
  view.up_W = frame.up;
  // the extent across gravity, and the top
  const MatX3d& V = env.model().mesh.V;
  double top = -std::numeric_limits<double>::infinity();
  view.lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  view.hi = -view.lo;
  for (Eigen::Index k = 0; k < V.rows(); ++k) {
    const Eigen::Vector3d p = V.row(k);
    const Eigen::Vector2d q(p.dot(view.e1_W), p.dot(view.e2_W));
    view.lo = view.lo.cwiseMin(q);
    view.hi = view.hi.cwiseMax(q);
    top = std::max(top, p.dot(view.up_W));
  }
  if (V.rows() == 0) {
    throw InputError(env.model().source, "the environment has no vertices to view");
  }
  view.cut = top + 0.02;
  if (!level) {
    return view;
  }
  // a level's view: the level nearest the height asked, cut under the next one up
  if (!std::isfinite(*level)) {
    throw std::invalid_argument("the level must be a finite height");
  }
  const std::vector<double> levels = supporting_levels(env, gravity_W, kLevelSlope, kLevelMinArea);
  const auto nearest = std::min_element(levels.begin(), levels.end(), [&](double a, double b) {
    return std::abs(a - *level) < std::abs(b - *level);
  });
  if (nearest == levels.end() || std::abs(*nearest - *level) > kLevelSnap) {
    std::ostringstream list;
    for (size_t k = 0; k < levels.size(); ++k) {
      list << (k ? ", " : "") << std::round(levels[k] * 1000) / 1000;
    }
    throw std::invalid_argument("no supporting level within 3 cm of " + std::to_string(*level) +
                                " m; the environment's levels are at " +
                                (levels.empty() ? std::string("(none)") : list.str()) + " m");
  }
  view.level = *nearest;
  view.floor = *nearest - kLevelDepth;
  if (nearest + 1 != levels.end()) {
    view.cut = *(nearest + 1) - 0.001;
  }
  return view;
}

Heatmap compute_heatmap(std::shared_ptr<const PlacementModel> object,
                        std::shared_ptr<const PlacementModel> env, const HeatmapOptions& options,
                        const std::function<void(const SweepProgress&)>& progress,
                        const std::atomic<bool>* stop) {
  const auto start = std::chrono::steady_clock::now();
  if (!(options.resolution > 0) || !std::isfinite(options.resolution)) {
    throw std::invalid_argument("the heatmap's resolution must be a positive number of metres");
  }
  Heatmap map;
  map.object = object->model().source;
  map.env = env->model().source;
  map.value_kind = options.value;
  map.resolution = options.resolution;
  map.view = top_view(*env, options.place.gravity_W, options.level);
  map.levels = supporting_levels(*env, options.place.gravity_W, kLevelSlope, kLevelMinArea);

  // (only the region asked for)
  if (options.region) {
    map.view.lo = map.view.lo.cwiseMax(options.region->min());
    map.view.hi = map.view.hi.cwiseMin(options.region->max());
    if (!(map.view.lo.array() < map.view.hi.array()).all()) {
      throw std::invalid_argument("the heatmap's region does not overlap the environment's view");
    }
  }
  // the grid: cells of the resolution, centred on the view's extent
  const Eigen::Vector2d extent = map.view.hi - map.view.lo;
  const double w = std::max(1.0, std::ceil(extent.x() / options.resolution - 1e-9));
  const double h = std::max(1.0, std::ceil(extent.y() / options.resolution - 1e-9));
  if (w * h > double(options.max_cells)) {
    throw std::invalid_argument("a resolution of " + std::to_string(options.resolution) +
                                " m makes " + std::to_string(int64_t(w * h)) + " cells; at most " +
                                std::to_string(options.max_cells));
  }
  map.width = int(w);
  map.height = int(h);
  const Eigen::Vector2d centre = 0.5 * (map.view.lo + map.view.hi);
  map.view.lo = centre - 0.5 * options.resolution * Eigen::Vector2d(w, h);
  map.view.hi = centre + 0.5 * options.resolution * Eigen::Vector2d(w, h);
  const size_t cells = size_t(map.width) * size_t(map.height);
  map.value.assign(cells, std::nan(""));
  map.verdict.assign(cells, CellVerdict::kNoSurface);
  map.p_W.assign(cells, Eigen::Vector3d::Constant(std::nan("")));

  // each cell's surface point: what the view sees at its centre, on the level for a level's view
  parallel_for(size_t(0), cells, [&](size_t k) {
    const int i = int(k / size_t(map.width)), j = int(k % size_t(map.width));
    const ViewHit hit = view_hit(*env, map.view, map.view.lo.x() + (j + 0.5) * options.resolution,
                                 map.view.lo.y() + (i + 0.5) * options.resolution);
    if (hit.face >= 0 && hit.p_W.dot(map.view.up_W) >= map.view.floor) {
      map.p_W[k] = hit.p_W;
    }
  });
  std::vector<size_t> surface;
  ClickSet clicks;
  clicks.kind = ClickSet::Kind::kPoints;
  for (size_t k = 0; k < cells; ++k) {
    if (map.p_W[k].allFinite()) {
      surface.push_back(k);
      clicks.points.push_back(map.p_W[k]);
    }
  }

  // the cells' placements through the batch engine: at each click itself
  PlacementOptions place_options = options.place;
  place_options.click_only = true;
  place_options.clearance = false;  // (no map shows it, and it is a query's costliest step)
  place_options.all = place_options.all || options.value == HeatmapValue::kPoses;
  if (!surface.empty()) {
    // (bad contact points and the like fail here, once, with the file named)
    const PlacementResult first = place(*object, *env, clicks.points.front(), place_options);
    if (first.object_clusters.empty()) {
      throw InputError(map.object, "the object has no contact cluster or hull facet to rest on");
    }
    SweepSpec spec;
    SweepModel o, e;
    o.source = map.object;
    o.prepared = object;
    e.source = map.env;
    e.prepared = env;
    spec.objects = {o};
    spec.envs = {e};
    spec.clicks = clicks;
    spec.place = place_options;
    spec.cache_dir = options.cache_dir;
    spec.batch = options.batch;
    const TemporaryStore temporary;
    ResultStore store(options.db.empty() ? temporary.path : options.db);
    const SweepSummary summary = run_sweep(spec, store, progress, stop);
    if (summary.stopped) {
      map.stopped = true;
      map.committed = summary.ran;
      return map;
    }
    // read back: a job per surface cell, in cell order
    const std::vector<JobRow> rows = store.jobs();
    if (rows.size() != surface.size()) {
      throw std::runtime_error("the heatmap's store holds " + std::to_string(rows.size()) +
                               " cells, not " + std::to_string(surface.size()));
    }
    for (size_t r = 0; r < rows.size(); ++r) {
      const JobRow& row = rows[r];
      const size_t k = surface[size_t(row.click)];
      if (!row.error.empty()) {
        throw std::runtime_error("heatmap cell at " + std::to_string(row.p_WClick.x()) + ", " +
                                 std::to_string(row.p_WClick.y()) + ": " + row.error);
      }
      map.verdict[k] = job_verdict(row);
      if (row.has_best) {
        map.value[k] =
            options.value == HeatmapValue::kMargin ? row.best.margin : double(row.placements);
      }
    }
  }
  for (const CellVerdict v : map.verdict) {
    ++map.counts[size_t(v)];
  }
  map.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return map;
}

nlohmann::json heatmap_json(const Heatmap& map) {
  nlohmann::json values = nlohmann::json::array(), rejected = nlohmann::json::array();
  for (int i = 0; i < map.height; ++i) {
    nlohmann::json value_row = nlohmann::json::array(), rejected_row = nlohmann::json::array();
    for (int j = 0; j < map.width; ++j) {
      const size_t k = size_t(i) * size_t(map.width) + size_t(j);
      value_row.push_back(std::isfinite(map.value[k]) ? nlohmann::json(map.value[k])
                                                      : nlohmann::json());
      rejected_row.push_back(cell_verdict_name(map.verdict[k]));
    }
    values.push_back(value_row);
    rejected.push_back(rejected_row);
  }
  nlohmann::json counts = nlohmann::json::object();
  for (int v = 0; v < kCellVerdicts; ++v) {
    counts[cell_verdict_name(CellVerdict(v))] = map.counts[size_t(v)];
  }
  const auto vec = [](const Eigen::Vector3d& x) { return nlohmann::json{x.x(), x.y(), x.z()}; };
  return {{"resolution", map.resolution},
          {"origin", {map.view.lo.x(), map.view.lo.y()}},
          {"width", map.width},
          {"height", map.height},
          {"values", values},
          {"rejected_by", rejected},
          {"value", heatmap_value_name(map.value_kind)},
          {"counts", counts},
          {"level", map.view.level ? nlohmann::json(*map.view.level) : nlohmann::json()},
          {"levels", map.levels},
          {"cut", map.view.cut},
          {"axes", {{"x", vec(map.view.e1_W)}, {"y", vec(map.view.e2_W)}}},
          {"object", map.object},
          {"env", map.env},
          {"time_s", map.time_s}};
}

}  // namespace plinth
