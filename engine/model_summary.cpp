// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/model_summary.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace plinth {
namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string vec_text(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.6g, %.6g, %.6g]", v.x(), v.y(), v.z());
  return buf;
}

}  // namespace

std::string repairs_text(const RepairReport& r) {
  std::string out;
  auto add = [&](int64_t n, const char* what) {
    if (n) {
      // appended piece by piece (GCC 12 warns falsely on a chain of string +)
      out.append(out.empty() ? "" : ", ").append(std::to_string(n)).append(" ").append(what);
    }
  };
  add(r.welded_vertices, "vertices welded");
  add(r.unreferenced_vertices, "unused vertices dropped");
  add(r.degenerate_faces, "degenerate faces dropped");
  add(r.zero_area_faces, "zero-area faces kept");
  add(r.duplicate_faces, "duplicate faces dropped");
  add(r.folded_faces, "folded faces dropped");
  add(r.flipped_faces, "faces flipped");
  add(r.polygons_split, "polygons triangulated");
  add(r.orientation_conflicts, "edges left unorientable");
  return out.empty() ? "none" : out;
}

nlohmann::json model_json(const Model& m) {
  const MeshStats& s = m.stats;
  const RepairReport& r = m.repairs;
  nlohmann::json j = {
      {"model", m.source},
      {"format", m.format},
      {"scale", m.scale},
      {"vertices", s.vertices},
      {"triangles", s.triangles},
      {"file_faces", m.mesh.file_faces},
      {"parts", s.parts},
      {"components", s.components},
      {"closed", s.closed},
      {"genus", s.genus ? nlohmann::json(*s.genus) : nlohmann::json(nullptr)},
      {"border_edges", s.border_edges},
      {"nonmanifold_edges", s.nonmanifold_edges},
      {"bbox", {{"min", vec(s.bbox_min)}, {"max", vec(s.bbox_max)}}},
      {"area", s.area},
      {"volume", s.volume ? nlohmann::json(*s.volume) : nlohmann::json(nullptr)},
      {"centroid", vec(m.centroid())},
      {"centroid_kind", s.volume_centroid ? "volume" : "surface"},
      {"surface_centroid", vec(s.surface_centroid)},
      {"weld_tolerance", m.weld_tolerance},
      {"repairs",
       {{"welded_vertices", r.welded_vertices},
        {"unreferenced_vertices", r.unreferenced_vertices},
        {"degenerate_faces", r.degenerate_faces},
        {"zero_area_faces", r.zero_area_faces},
        {"duplicate_faces", r.duplicate_faces},
        {"folded_faces", r.folded_faces},
        {"flipped_faces", r.flipped_faces},
        {"polygons_split", r.polygons_split},
        {"orientation_conflicts", r.orientation_conflicts}}},
  };
  if (m.from_cloud) {
    j["cloud"] = {{"points", m.cloud_points},
                  {"invalid_points", m.cloud_invalid_points},
                  {"dropped_triangles", m.cloud_dropped_triangles}};
  }
  return j;
}

std::string model_text(const Model& m) {
  const MeshStats& s = m.stats;
  std::ostringstream out;
  const Eigen::Vector3d size = s.bbox_max - s.bbox_min;
  out << "model        " << m.source << " (" << m.format << ")\n";
  out << "vertices     " << s.vertices << "\n";
  out << "triangles    " << s.triangles << " (from " << m.mesh.file_faces << " file faces)\n";
  out << "parts        " << s.parts << ", " << s.components << " connected components\n";
  out << "closed       " << (s.closed ? "yes" : "no");
  if (s.genus) {
    out << ", genus " << *s.genus;
  }
  out << " (" << s.border_edges << " border edges, " << s.nonmanifold_edges
      << " non-manifold edges)\n";
  out << "bounding box " << vec_text(s.bbox_min) << " .. " << vec_text(s.bbox_max) << " m, size "
      << fmt("%.4g", size.x()) << " x " << fmt("%.4g", size.y()) << " x " << fmt("%.4g", size.z())
      << (m.scale != 1.0 ? " (scaled by " + fmt("%.6g", m.scale) + ")" : "") << "\n";
  out << "area         " << fmt("%.6g", s.area) << " m²\n";
  out << "volume       " << (s.volume ? fmt("%.6g", *s.volume) + " m³" : "- (not closed)") << "\n";
  out << "centroid     " << vec_text(m.centroid()) << " m ("
      << (s.volume_centroid ? "of the volume" : "of the surface") << ")\n";
  if (m.from_cloud) {
    out << "cloud        " << m.cloud_points << " points, " << m.cloud_invalid_points
        << " missing, " << m.cloud_dropped_triangles
        << " triangles cut at depth jumps or long edges\n";
  }
  out << "repairs      " << repairs_text(m.repairs) << "\n";
  return out.str();
}

nlohmann::json clusters_json(const Model& m, const ClusteredModel& c) {
  nlohmann::json list = nlohmann::json::array();
  for (const Cluster& k : c.clusters) {
    nlohmann::json neighbors = nlohmann::json::array();
    for (const ClusterNeighbor& n : k.neighbors) {
      neighbors.push_back(n.cluster);
    }
    list.push_back({{"id", k.id},
                    {"area", k.area},
                    {"normal", vec(k.n_M)},
                    {"cog", vec(k.p_MC)},
                    {"convexity", convexity_name(k.convexity)},
                    {"table_leg", k.table_leg},
                    {"parts", k.parts},
                    {"triangles", k.faces.size()},
                    {"neighbors", neighbors},
                    {"holes", k.holes},
                    {"contact", k.contact}});
  }

  // each file face takes the cluster of its first triangle; faces repair dropped stay -1
  std::vector<int32_t> file_cluster(size_t(m.mesh.file_faces), -1);
  for (size_t t = 0; t < c.face_cluster.size(); ++t) {
    int32_t& slot = file_cluster[size_t(m.mesh.face_source[t])];
    if (slot < 0) {
      slot = c.face_cluster[t];
    }
  }
  return {{"model", m.source},
          {"triangles", m.stats.triangles},
          {"time_s", c.time_s},
          {"clusters", list},
          {"face_cluster", file_cluster}};
}

std::string clusters_text(const Model& m, const ClusteredModel& c) {
  std::ostringstream out;
  int convex = 0, concave = 0, legs = 0;
  for (const Cluster& k : c.clusters) {
    convex += k.convexity == Convexity::kConvex;
    concave += k.convexity == Convexity::kConcave;
    legs += k.table_leg;
  }
  out << "model        " << m.source << " (" << m.stats.triangles << " triangles)\n";
  out << "clusters     " << c.clusters.size() << " (" << convex << " convex, " << concave
      << " concave, " << int(c.clusters.size()) - convex - concave << " not classified; " << legs
      << " table-leg clusters from " << c.planar_clusters << " planar ones)\n";
  out << "time         " << fmt("%.2f", c.time_s * 1e3) << " ms (adjacency, clustering, parameters)"
      << (c.cache == CacheResult::kNone ? "" : std::string(", cache ") + cache_result_name(c.cache))
      << "\n";

  // the largest clusters by area
  std::vector<const Cluster*> by_area;
  for (const Cluster& k : c.clusters) {
    by_area.push_back(&k);
  }
  std::sort(by_area.begin(), by_area.end(),
            [](const Cluster* a, const Cluster* b) { return a->area > b->area; });
  out << "largest      id      area m2  normal                       convexity      parts holes\n";
  for (size_t i = 0; i < std::min<size_t>(8, by_area.size()); ++i) {
    const Cluster& k = *by_area[i];
    char line[160];
    std::snprintf(line, sizeof line,
                  "             %-6d %9.4g  [%6.3f, %6.3f, %6.3f]   %-14s %5d %5d\n", k.id, k.area,
                  k.n_M.x(), k.n_M.y(), k.n_M.z(), convexity_name(k.convexity), k.parts, k.holes);
    out << line;
  }
  return out.str();
}

}  // namespace plinth
