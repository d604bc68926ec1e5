// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/placement_summary.h"

#include <cstdio>
#include <numbers>
#include <sstream>

namespace plinth {
namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json placement_json(const Placement& p) {
  const Eigen::Quaterniond q(p.X_WO.linear());
  return {{"position", vec(p.X_WO.translation())},
          {"quaternion", {q.x(), q.y(), q.z(), q.w()}},
          {"object_cluster", p.object_cluster},
          {"env_cluster", p.env_cluster},
          {"kind", placement_kind_name(p.kind)},
          {"contact", p.hull_facet >= 0 ? "hull_facet" : "cluster"},
          {"hull_facet", p.hull_facet},
          {"margin", p.margin},
          {"clearance", p.clearance},
          {"click_distance", p.click_distance},
          {"at_click", p.at_click},
          {"yaw_deg", p.yaw * 180.0 / std::numbers::pi},
          {"reach", p.q_reach.size() > 0 ? nlohmann::json(true) : nlohmann::json()},
          {"reach_by", p.q_reach.size() == 0 ? nlohmann::json()
                       : p.reach_by_map      ? nlohmann::json("map, confirmed by ik")
                                             : nlohmann::json("ik")},
          {"joints", std::vector<double>(p.q_reach.data(), p.q_reach.data() + p.q_reach.size())},
          {"preplace_joints",
           std::vector<double>(p.q_preplace.data(), p.q_preplace.data() + p.q_preplace.size())}};
}

nlohmann::json placement_json(const PlacementModel& object, const PlacementModel& env,
                              const PlacementResult& r) {
  using nlohmann::json;
  json placements = json::array();
  for (const Placement& p : r.placements) {
    placements.push_back(placement_json(p));
  }
  json rejected = json::object();
  for (int t = 0; t < kPlacementTests; ++t) {
    rejected[placement_test_name(PlacementTest(t))] = r.rejected[size_t(t)];
  }
  const Model& o = object.model();
  return {
      {"object", o.source},
      {"env", env.model().source},
      {"placements", placements},
      {"rejected", rejected},
      {"reach_answers",
       {{"map_rejected", r.reach.map_rejected},
        {"ik_rejected", r.reach.ik_rejected},
        {"ik_confirmed", r.reach.ik_confirmed}}},
      {"candidates", r.candidates},
      {"evaluated", r.evaluated},
      {"rays", r.rays},
      {"click", {{"surface_point", vec(r.p_WK)}, {"env_cluster", r.click_cluster}}},
      {"env_clusters", r.env_clusters},
      {"object_clusters", r.object_clusters},
      {"cog",
       {{"point_O", vec(o.centroid())}, {"of", o.stats.volume_centroid ? "volume" : "surface"}}},
      {"note", r.note},
      {"time_s", r.time_s}};
}

std::string placement_text(const PlacementModel& object, const PlacementModel& env,
                           const PlacementResult& r) {
  std::ostringstream out;
  out << "object       " << object.model().source << " (" << r.object_clusters.size()
      << " contact clusters)\n";
  out << "env          " << env.model().source << " (click on cluster " << r.click_cluster << ", "
      << r.env_clusters.size() << " tried)\n";
  out << "candidates   " << r.candidates << " (" << r.evaluated << " tested; rejected:";
  for (int t = 0; t < kPlacementTests; ++t) {
    out << " " << r.rejected[size_t(t)] << " " << placement_test_name(PlacementTest(t));
  }
  if (r.reach.map_rejected + r.reach.ik_rejected + r.reach.ik_confirmed > 0) {
    out << ")\nreach        " << r.reach.map_rejected << " rejected by the map, "
        << r.reach.ik_rejected << " by exact IK, " << r.reach.ik_confirmed
        << " confirmed by exact IK";
  }
  char time[64];
  std::snprintf(time, sizeof time, "%.3f", r.time_s * 1e3);
  out << ")\ntime         " << time << " ms\n";
  if (r.placements.empty()) {
    out << "placements   none: " << r.note << "\n";
    return out.str();
  }
  out << "placements   " << r.placements.size() << ", best first\n";
  out << "  kind  object env   yaw   position (m)                    margin    clearance  "
         "click   (object: cluster, or hN: hull facet N)\n";
  for (size_t k = 0; k < std::min<size_t>(10, r.placements.size()); ++k) {
    const Placement& p = r.placements[k];
    const Eigen::Vector3d t = p.X_WO.translation();
    char line[200];
    const std::string contact =
        p.hull_facet >= 0 ? "h" + std::to_string(p.hull_facet) : std::to_string(p.object_cluster);
    std::snprintf(line, sizeof line,
                  "  %-5s %6s %5d %5.0f  [%8.4f, %8.4f, %8.4f]  %8.4f  %9.4f  %6.4f%s\n",
                  placement_kind_name(p.kind), contact.c_str(), p.env_cluster,
                  p.yaw * 180.0 / std::numbers::pi, t.x(), t.y(), t.z(), p.margin, p.clearance,
                  p.click_distance, p.at_click ? "" : " (ECoG)");
    out << line;
  }
  if (r.placements.size() > 10) {
    out << "  ... " << r.placements.size() - 10 << " more (see --json)\n";
  }
  return out.str();
}

}  // namespace plinth
