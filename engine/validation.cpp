// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/validation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

#include "engine/placement_summary.h"
#include "kernels/parallel_for.h"

namespace plinth {
namespace {

// a uniform double in [0, 1) from 53 bits of the generator (the same on every platform, unlike
// std::uniform_real_distribution)
double unit(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<Eigen::Vector3d> sample_clicks(
    const Mesh& mesh, int n, const Eigen::Vector3d& gravity_W, double max_slope, uint64_t seed,
    const std::function<bool(const Eigen::Vector3d&)>& keep) {
  // the upward faces and their cumulative area
  const Eigen::Vector3d up = -gravity_W.normalized();
  const double min_cos = std::cos(max_slope);
  std::vector<int32_t> faces;
  std::vector<double> cumulative;
  double total = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    const Eigen::Vector3d w = (b - a).cross(c - a);
    const double area = 0.5 * w.norm();
    if (area > 0 && w.normalized().dot(up) >= min_cos) {
      total += area;
      faces.push_back(int32_t(f));
      cumulative.push_back(total);
    }
  }
  std::vector<Eigen::Vector3d> clicks;
  if (faces.empty()) {
    return clicks;
  }
  // area-weighted faces, uniform points on them (those `keep` refuses drawn again)
  std::mt19937_64 rng(seed);
  const int64_t max_draws = keep ? 100 * int64_t(n) : int64_t(n);
  for (int64_t draw = 0; draw < max_draws && int64_t(clicks.size()) < n; ++draw) {
    const double t = unit(rng) * total;
    const size_t i = std::min(
        size_t(std::upper_bound(cumulative.begin(), cumulative.end(), t) - cumulative.begin()),
        faces.size() - 1);
    double u = unit(rng), v = unit(rng);
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    const int32_t f = faces[i];
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
                          c = mesh.V.row(mesh.F(f, 2));
    const Eigen::Vector3d p = a + u * (b - a) + v * (c - a);
    if (!keep || keep(p)) {
      clicks.push_back(p);
    }
  }
  return clicks;
}

double ValidationReport::precision() const {
  return judged > 0 ? double(stayed) / double(judged) : std::numeric_limits<double>::quiet_NaN();
}

ValidationReport validate(const std::vector<const PlacementModel*>& objects,
                          const std::vector<const PlacementModel*>& envs,
                          const ValidationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  // the referee's pieces and the clicks of each model
  std::vector<std::vector<MatX3d>> object_pieces, env_pieces;
  for (const PlacementModel* o : objects) {
    object_pieces.push_back(convex_pieces(o->model().mesh, options.pieces, options.cache_dir));
  }
  std::vector<std::vector<Eigen::Vector3d>> clicks;
  for (size_t e = 0; e < envs.size(); ++e) {
    env_pieces.push_back(convex_pieces(envs[e]->model().mesh, options.pieces, options.cache_dir));
    clicks.push_back(sample_clicks(envs[e]->model().mesh, options.clicks_per_env,
                                   options.place.gravity_W, options.max_slope,
                                   options.seed + 0x9e3779b97f4a7c15ull * e));
  }

  // the queries: every object at every click of every environment
  struct Query {
    int32_t object, env;
    Eigen::Vector3d click;
  };
  std::vector<Query> queries;
  for (size_t o = 0; o < objects.size(); ++o) {
    for (size_t e = 0; e < envs.size(); ++e) {
      for (const Eigen::Vector3d& c : clicks[e]) {
        queries.push_back({int32_t(o), int32_t(e), c});
      }
    }
  }

  // each query placed and its answer refereed, in parallel
  RefereeOptions referee_options = options.referee;
  referee_options.drop.gravity_W = 9.81 * options.place.gravity_W.normalized();
  std::vector<std::vector<ValidationTrial>> answers(queries.size());
  std::vector<char> empty(queries.size(), 0);
  parallel_for(size_t(0), queries.size(), [&](size_t q) {
    const Query& query = queries[q];
    const PlacementModel& object = *objects[size_t(query.object)];
    const PlacementResult r = place(object, *envs[size_t(query.env)], query.click, options.place);
    empty[q] = r.placements.empty() ? 1 : 0;
    const size_t n =
        options.every_placement ? r.placements.size() : std::min<size_t>(1, r.placements.size());
    for (size_t k = 0; k < n; ++k) {
      ValidationTrial t;
      t.object = query.object;
      t.env = query.env;
      t.click = query.click;
      t.rank = int32_t(k);
      t.placement = r.placements[k];
      t.verdict = referee(object_pieces[size_t(query.object)], object.model().centroid(),
                          env_pieces[size_t(query.env)], t.placement, referee_options);
      answers[q].push_back(t);
    }
  });

  // the report, in query order
  ValidationReport report;
  report.queries = int64_t(queries.size());
  for (size_t q = 0; q < queries.size(); ++q) {
    report.empty_queries += empty[q];
    for (const ValidationTrial& t : answers[q]) {
      report.judged += t.verdict.judged ? 1 : 0;
      report.stayed += t.verdict.judged && t.verdict.stays ? 1 : 0;
      report.trials.push_back(t);
    }
  }
  report.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

nlohmann::json validation_json(const std::vector<const PlacementModel*>& objects,
                               const std::vector<const PlacementModel*>& envs,
                               const ValidationReport& report) {
  using nlohmann::json;
  json object_names = json::array(), env_names = json::array(), trials = json::array();
  for (const PlacementModel* o : objects) {
    object_names.push_back(o->model().source);
  }
  for (const PlacementModel* e : envs) {
    env_names.push_back(e->model().source);
  }
  for (const ValidationTrial& t : report.trials) {
    const RefereeVerdict& v = t.verdict;
    trials.push_back({{"object", t.object},
                      {"env", t.env},
                      {"click", {t.click.x(), t.click.y(), t.click.z()}},
                      {"rank", t.rank},
                      {"placement", placement_json(t.placement)},
                      {"physics",
                       {{"judged", v.judged},
                        {"stays", v.stays},
                        {"moved", v.moved},
                        {"turned_deg", v.turned * 180 / std::numbers::pi}}}});
  }
  const double p = report.precision();
  return {{"objects", object_names},
          {"envs", env_names},
          {"queries", report.queries},
          {"empty_queries", report.empty_queries},
          {"judged", report.judged},
          {"stayed", report.stayed},
          {"precision", std::isnan(p) ? json() : json(p)},
          {"time_s", report.time_s},
          {"trials", trials}};
}

std::string validation_text(const std::vector<const PlacementModel*>& objects,
                            const std::vector<const PlacementModel*>& envs,
                            const ValidationReport& report, int max_failures) {
  std::ostringstream out;
  char line[512];
  // the counts per environment and overall
  const auto counts = [&](int32_t env, const char* name) {
    int64_t trials = 0, judged = 0, stayed = 0;
    for (const ValidationTrial& t : report.trials) {
      if (env < 0 || t.env == env) {
        ++trials;
        judged += t.verdict.judged ? 1 : 0;
        stayed += t.verdict.judged && t.verdict.stays ? 1 : 0;
      }
    }
    std::snprintf(line, sizeof line, "%-12s %lld of %lld judged placements stay (%.2f%%)", name,
                  static_cast<long long>(stayed), static_cast<long long>(judged),
                  judged > 0 ? 100.0 * double(stayed) / double(judged) : 0.0);
    out << line;
    if (trials > judged) {
      out << "; " << trials - judged << " not judged (starting inside a piece)";
    }
    out << "\n";
  };
  out << "validate     " << objects.size() << " objects x " << envs.size()
      << " environments: " << report.queries << " queries, " << report.empty_queries
      << " with no placement\n";
  counts(-1, "physics");
  for (size_t e = 0; e < envs.size() && envs.size() > 1; ++e) {
    counts(int32_t(e), ("  env " + std::to_string(e)).c_str());
    out << "               " << envs[e]->model().source << "\n";
  }
  // the placements that moved
  int shown = 0;
  for (const ValidationTrial& t : report.trials) {
    if (!t.verdict.judged || t.verdict.stays) {
      continue;
    }
    if (shown == 0) {
      out << "did not stay:\n";
    }
    if (shown++ == max_failures) {
      out << "  ...\n";
      break;
    }
    const Placement& p = t.placement;
    std::snprintf(line, sizeof line,
                  "  %s on env %d at %.3f,%.3f,%.3f: %s on %s %d, moved %.1f mm, turned %.1f "
                  "deg\n",
                  objects[size_t(t.object)]->model().source.c_str(), t.env, t.click.x(),
                  t.click.y(), t.click.z(), placement_kind_name(p.kind),
                  p.hull_facet >= 0 ? "hull facet" : "cluster",
                  p.hull_facet >= 0 ? p.hull_facet : p.object_cluster, 1000 * t.verdict.moved,
                  t.verdict.turned * 180 / std::numbers::pi);
    out << line;
  }
  std::snprintf(line, sizeof line, "time         %.1f s\n", report.time_s);
  out << line;
  return out.str();
}

}  // namespace plinth
