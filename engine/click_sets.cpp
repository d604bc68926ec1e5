// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/click_sets.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "engine/validation.h"

namespace plinth {
namespace {

constexpr double kRoomAbove = 0.01;  // metres of free space a click needs above it
constexpr double kClickLift = 1e-3;  // a random click's room is looked for from this high up

// a number of the click set's text, or an error naming it
double number(const std::string& text, const std::string& what) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v)) {
    throw std::invalid_argument("clicks: " + what + " '" + text + "' is not a number");
  }
  return v;
}

std::vector<std::string> split(const std::string& text, char by) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, by)) {
    parts.push_back(part);
  }
  return parts;
}

}  // namespace

ClickSet parse_click_set(const std::string& text) {
  ClickSet set;
  const std::vector<std::string> parts = split(text, ':');
  if (parts.size() == 2 && parts[0] == "grid") {
    set.kind = ClickSet::Kind::kGrid;
    set.spacing = number(parts[1], "the grid spacing");
    if (!(set.spacing >= 1e-3)) {
      throw std::invalid_argument("clicks: the grid spacing must be at least 1 mm");
    }
    return set;
  }
  if ((parts.size() == 2 || parts.size() == 3) && parts[0] == "random") {
    set.kind = ClickSet::Kind::kRandom;
    const double n = number(parts[1], "the number of clicks");
    if (!(n >= 1 && n <= 1e6 && n == std::floor(n))) {
      throw std::invalid_argument("clicks: random:N needs a whole N from 1 to 1000000");
    }
    set.count = int(n);
    if (parts.size() == 3) {
      const double seed = number(parts[2], "the seed");
      if (!(seed >= 0 && seed == std::floor(seed) && seed < 0x1p53)) {
        throw std::invalid_argument("clicks: the seed must be a whole number from 0");
      }
      set.seed = uint64_t(seed);
    }
    return set;
  }
  // explicit points
  set.kind = ClickSet::Kind::kPoints;
  for (const std::string& point : split(text, ';')) {
    const std::vector<std::string> xyz = split(point, ',');
    if (xyz.size() != 3) {
      throw std::invalid_argument(
          "clicks: '" + text + "' is neither grid:SPACING, random:N[:SEED] nor X,Y,Z[;X,Y,Z...]");
    }
    set.points.emplace_back(number(xyz[0], "x"), number(xyz[1], "y"), number(xyz[2], "z"));
  }
  return set;
}

std::string click_set_text(const ClickSet& set) {
  std::ostringstream out;
  out.precision(17);
  switch (set.kind) {
    case ClickSet::Kind::kGrid:
      out << "grid:" << set.spacing;
      break;
    case ClickSet::Kind::kRandom:
      out << "random:" << set.count << ":" << set.seed;
      break;
    case ClickSet::Kind::kPoints:
      for (size_t k = 0; k < set.points.size(); ++k) {
        out << (k ? ";" : "") << set.points[k].x() << "," << set.points[k].y() << ","
            << set.points[k].z();
      }
      break;
  }
  out << " slope " << set.max_slope;
  if (set.region) {
    const Eigen::Vector3d lo = set.region->min(), hi = set.region->max();
    out << " region " << lo.x() << "," << lo.y() << "," << lo.z() << " " << hi.x() << "," << hi.y()
        << "," << hi.z();
  }
  return out.str();
}

nlohmann::json click_set_json(const ClickSet& set) {
  const char* kinds[] = {"grid", "random", "points"};
  nlohmann::json points = nlohmann::json::array();
  for (const Eigen::Vector3d& p : set.points) {
    points.push_back({p.x(), p.y(), p.z()});
  }
  nlohmann::json region;
  if (set.region) {
    const Eigen::Vector3d lo = set.region->min(), hi = set.region->max();
    region = {{lo.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), hi.z()}};
  }
  return {{"kind", kinds[int(set.kind)]},
          {"spacing", set.spacing},
          {"count", set.count},
          {"seed", set.seed},
          {"points", points},
          {"max_slope", set.max_slope},
          {"region", region}};
}

ClickSet click_set_from_json(const nlohmann::json& j) {
  const auto point = [](const nlohmann::json& p) {
    const auto xyz = p.get<std::vector<double>>();
    if (xyz.size() != 3) {
      throw std::invalid_argument("a click set's point is 3 numbers");
    }
    return Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  };
  try {
    ClickSet set;
    const std::string kind = j.at("kind").get<std::string>();
    if (kind != "grid" && kind != "random" && kind != "points") {
      throw std::invalid_argument("a click set's kind is grid, random or points, not " + kind);
    }
    set.kind = kind == "grid"     ? ClickSet::Kind::kGrid
               : kind == "random" ? ClickSet::Kind::kRandom
                                  : ClickSet::Kind::kPoints;
    set.spacing = j.at("spacing").get<double>();
    set.count = j.at("count").get<int>();
    set.seed = j.at("seed").get<uint64_t>();
    for (const nlohmann::json& p : j.at("points")) {
      set.points.push_back(point(p));
    }
    set.max_slope = j.at("max_slope").get<double>();
    if (!j.at("region").is_null()) {
      set.region = Eigen::AlignedBox3d(point(j.at("region").at(0)), point(j.at("region").at(1)));
    }
    return set;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("a click set's description is malformed: ") + e.what());
  }
}

GravityFrame gravity_frame(const Eigen::Vector3d& gravity_W) {
  GravityFrame f;
  f.up = -gravity_W.normalized();
  const Eigen::Vector3d a =
      std::abs(f.up.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  f.e1 = (a - a.dot(f.up) * f.up).normalized();
  f.e2 = f.up.cross(f.e1);
  return f;
}

std::vector<Eigen::Vector3d> clicks_for(const PlacementModel& env, const ClickSet& set,
                                        const Eigen::Vector3d& gravity_W, int env_index) {
  const Mesh& mesh = env.model().mesh;
  if (set.kind == ClickSet::Kind::kPoints) {
    return set.points;
  }
  if (set.kind == ClickSet::Kind::kRandom) {
    // the room a grid click needs: not inside a closed part (a leg's top under its board), and
    // nothing within 1 cm above
    const Eigen::Vector3d up = -gravity_W.normalized();
    const auto room_above = [&](const Eigen::Vector3d& p) {
      const Eigen::Vector3d q = p + kClickLift * up;
      return !env.inside_solid(q) && env.rays().intersect(q, up, kRoomAbove - kClickLift).face < 0;
    };
    return sample_clicks(mesh, set.count, gravity_W, set.max_slope,
                         set.seed + 0x9e3779b97f4a7c15ull * uint64_t(env_index), room_above);
  }
  // the grid's frame: up against gravity, two axes across it
  const GravityFrame frame = gravity_frame(gravity_W);
  const Eigen::Vector3d &e1 = frame.e1, &e2 = frame.e2, &up = frame.up;
  // the box's extent in that frame
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    const Eigen::Vector3d p = mesh.V.row(v);
    const Eigen::Vector3d c(p.dot(e1), p.dot(e2), p.dot(up));
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  // clipped to the region's extent across gravity
  if (set.region) {
    Eigen::Vector3d r_lo = Eigen::Vector3d::Constant(INFINITY), r_hi = -r_lo;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p = set.region->corner(Eigen::AlignedBox3d::CornerType(k));
      const Eigen::Vector3d c(p.dot(e1), p.dot(e2), p.dot(up));
      r_lo = r_lo.cwiseMin(c);
      r_hi = r_hi.cwiseMax(c);
    }
    // (across gravity only: the rays still start above the whole environment)
    lo.head<2>() = lo.head<2>().cwiseMax(r_lo.head<2>());
    hi.head<2>() = hi.head<2>().cwiseMin(r_hi.head<2>());
  }
  std::vector<Eigen::Vector3d> clicks;
  if (mesh.V.rows() == 0 || !(lo.array() <= hi.array()).all()) {
    return clicks;
  }
  // cells centred on the box; each line's ray from above the top down through the bottom
  const double min_cos = std::cos(set.max_slope);
  const int n1 = std::max(1, int(std::floor((hi.x() - lo.x()) / set.spacing)) + 1);
  const int n2 = std::max(1, int(std::floor((hi.y() - lo.y()) / set.spacing)) + 1);
  const double o1 = 0.5 * (lo.x() + hi.x()) - 0.5 * (n1 - 1) * set.spacing;
  const double o2 = 0.5 * (lo.y() + hi.y()) - 0.5 * (n2 - 1) * set.spacing;
  const double height = hi.z() - lo.z() + 0.04;
  std::vector<int32_t> faces;
  for (int i = 0; i < n1; ++i) {
    for (int j = 0; j < n2; ++j) {
      const Eigen::Vector3d origin =
          (o1 + i * set.spacing) * e1 + (o2 + j * set.spacing) * e2 + (hi.z() + 0.02) * up;
      env.rays().all_hits(origin, -up, height, 64, faces);
      double t_above = 0;  // the crossing above: the ray's start, then each face's
      for (int32_t f : faces) {
        // where the line crosses the face's plane
        const Eigen::Vector3d p0 = mesh.V.row(mesh.F(f, 0)), p1 = mesh.V.row(mesh.F(f, 1)),
                              p2 = mesh.V.row(mesh.F(f, 2));
        const Eigen::Vector3d w = (p1 - p0).cross(p2 - p0);
        const double along = (-up).dot(w);
        if (!(w.norm() > 0) || along == 0) {
          continue;
        }
        const double t = (p0 - origin).dot(w) / along;
        // (a line through an edge crosses both its faces once; a face with less than 1 cm of
        // room above it, such as a leg's top under a board, holds nothing)
        const bool upward = w.normalized().dot(up) >= min_cos;
        const Eigen::Vector3d p_WClick = origin - t * up;
        if (upward && t - t_above >= kRoomAbove &&
            (!set.region || set.region->exteriorDistance(p_WClick) <= 1e-9)) {
          clicks.push_back(p_WClick);
        }
        if (t - t_above > 1e-9) {
          t_above = t;
        }
      }
    }
  }
  return clicks;
}

}  // namespace plinth
