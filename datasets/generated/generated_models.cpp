// SPDX-License-Identifier: GPL-3.0-or-later
#include "datasets/generated/generated_models.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

#include "datasets/generated/box_union.h"
#include "datasets/generated/revolve.h"
#include "kernels/face_adjacency.h"
#include "kernels/orient_faces.h"

namespace plinth::gen {
namespace {

using Params = std::map<std::string, double>;
using Builder = std::function<void(const Params&, MatX3d&, MatX3i&)>;

Box box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return Box{Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1)};
}

// a box centred on the z axis with its base at z = 0
Box centred_box(double x, double y, double z) { return box(-x / 2, -y / 2, 0, x / 2, y / 2, z); }

// positive count parameter
int count(const Params& p, const char* key, int lo) {
  const double v = p.at(key);
  if (v != std::floor(v) || v < lo || v > 4096) {
    throw std::invalid_argument(std::string(key) + " must be a whole number in [" +
                                std::to_string(lo) + ", 4096]");
  }
  return int(v);
}

void build_box(const Params& p, MatX3d& V, MatX3i& F) {
  box_union({centred_box(p.at("x"), p.at("y"), p.at("z"))}, V, F);
}

void build_cube(const Params& p, MatX3d& V, MatX3i& F) {
  const double s = p.at("side");
  box_union({centred_box(s, s, s)}, V, F);
}

void build_l_shape(const Params& p, MatX3d& V, MatX3i& F) {
  // a foot along +x and an upright at x in [0, t]: the CoG lies far out over the foot
  const double a = p.at("foot"), b = p.at("height"), t = p.at("thickness"), d = p.at("depth");
  if (t >= a || t >= b) {
    throw std::invalid_argument("thickness must be less than foot and height");
  }
  box_union({box(0, -d / 2, 0, a, d / 2, t), box(0, -d / 2, 0, t, d / 2, b)}, V, F);
}

void build_open_tray(const Params& p, MatX3d& V, MatX3i& F) {
  // a floor and four walls of thickness `wall`, open at the top
  const double x = p.at("x"), y = p.at("y"), z = p.at("z"), w = p.at("wall");
  if (2 * w >= x || 2 * w >= y || w >= z) {
    throw std::invalid_argument("wall is too thick for the tray's size");
  }
  box_union(
      {centred_box(x, y, w), box(-x / 2, -y / 2, 0, -x / 2 + w, y / 2, z),
       box(x / 2 - w, -y / 2, 0, x / 2, y / 2, z), box(-x / 2, -y / 2, 0, x / 2, -y / 2 + w, z),
       box(-x / 2, y / 2 - w, 0, x / 2, y / 2, z)},
      V, F);
}

void build_cylinder(const Params& p, MatX3d& V, MatX3i& F) {
  const double r = p.at("radius"), h = p.at("height");
  std::vector<int32_t> rings;
  revolve({{0, 0}, {r, 0}, {r, h}, {0, h}}, count(p, "segments", 3), V, F, rings);
}

void build_table(const Params& p, MatX3d& V, MatX3i& F) {
  // a top slab on four square legs set in from the corners
  const double x = p.at("x"), y = p.at("y"), h = p.at("height"), t = p.at("top");
  const double l = p.at("leg"), in = p.at("inset");
  if (2 * (in + l) >= std::min(x, y) || t >= h) {
    throw std::invalid_argument("legs do not fit under the top");
  }
  std::vector<Box> boxes = {box(-x / 2, -y / 2, h - t, x / 2, y / 2, h)};
  for (int sx : {-1, 1}) {
    for (int sy : {-1, 1}) {
      const double cx = sx * (x / 2 - in - l / 2);
      const double cy = sy * (y / 2 - in - l / 2);
      boxes.push_back(box(cx - l / 2, cy - l / 2, 0, cx + l / 2, cy + l / 2, h - t));
    }
  }
  box_union(boxes, V, F);
}

void build_four_legged(const Params& p, MatX3d& V, MatX3i& F) {
  // a body on four legs under its corners, a head on top at the front (+x)
  const double bx = p.at("body_x"), by = p.at("body_y"), bz = p.at("body_z");
  const double l = p.at("leg"), lh = p.at("leg_height"), hd = p.at("head");
  if (2 * l >= std::min(bx, by) || hd >= bx || hd > by) {
    throw std::invalid_argument("legs or head do not fit the body");
  }
  std::vector<Box> boxes = {box(-bx / 2, -by / 2, lh, bx / 2, by / 2, lh + bz)};
  for (int sx : {-1, 1}) {
    for (int sy : {-1, 1}) {
      const double cx = sx * (bx / 2 - l / 2);
      const double cy = sy * (by / 2 - l / 2);
      boxes.push_back(box(cx - l / 2, cy - l / 2, 0, cx + l / 2, cy + l / 2, lh));
    }
  }
  boxes.push_back(box(bx / 2 - hd, -hd / 2, lh + bz, bx / 2, hd / 2, lh + bz + hd));
  box_union(boxes, V, F);
}

void build_bar_on_posts(const Params& p, MatX3d& V, MatX3i& F) {
  // a horizontal bar along x with its top at `height`, on two square posts near its ends
  const double L = p.at("length"), b = p.at("bar"), h = p.at("height"), s = p.at("post");
  if (s > b || b >= h || 2 * s >= L) {
    throw std::invalid_argument("posts must be no wider than the bar and fit under it");
  }
  box_union({box(-L / 2, -b / 2, h - b, L / 2, b / 2, h),
             box(-L / 2, -s / 2, 0, -L / 2 + s, s / 2, h - b),
             box(L / 2 - s, -s / 2, 0, L / 2, s / 2, h - b)},
            V, F);
}

void build_shelf(const Params& p, MatX3d& V, MatX3i& F) {
  // two side panels and `levels` boards, the lowest on the floor, the highest at the top
  const double w = p.at("width"), d = p.at("depth"), h = p.at("height");
  const double bt = p.at("board"), st = p.at("side");
  const int levels = count(p, "levels", 2);
  if (2 * st >= w || levels * bt >= h) {
    throw std::invalid_argument("boards or sides do not fit the shelf");
  }
  std::vector<Box> boxes = {box(-w / 2, -d / 2, 0, -w / 2 + st, d / 2, h),
                            box(w / 2 - st, -d / 2, 0, w / 2, d / 2, h)};
  for (int k = 0; k < levels; ++k) {
    const double z = k * (h - bt) / (levels - 1);
    boxes.push_back(box(-w / 2 + st, -d / 2, z, w / 2 - st, d / 2, z + bt));
  }
  box_union(boxes, V, F);
}

void build_plate_with_hole(const Params& p, MatX3d& V, MatX3i& F) {
  // a square plate with a square hole through its centre (genus 1)
  const double s = p.at("size"), hs = p.at("hole"), t = p.at("thickness");
  if (hs >= s) {
    throw std::invalid_argument("hole must be smaller than the plate");
  }
  box_union(
      {box(-s / 2, -s / 2, 0, s / 2, -hs / 2, t), box(-s / 2, hs / 2, 0, s / 2, s / 2, t),
       box(-s / 2, -hs / 2, 0, -hs / 2, hs / 2, t), box(hs / 2, -hs / 2, 0, s / 2, hs / 2, t)},
      V, F);
}

void build_tilted_plane(const Params& p, MatX3d& V, MatX3i& F) {
  // a thin slab turned about x by `angle` degrees, lifted so its lowest point is at z = 0
  const double x = p.at("x"), y = p.at("y"), t = p.at("thickness");
  box_union({box(-x / 2, -y / 2, -t, x / 2, y / 2, 0)}, V, F);
  const Eigen::Matrix3d R_WP =
      Eigen::AngleAxisd(p.at("angle") * std::numbers::pi / 180.0, Eigen::Vector3d::UnitX())
          .toRotationMatrix();
  V = (V * R_WP.transpose()).eval();
  V.col(2).array() -= V.col(2).minCoeff();
}

void build_wall_ledge(const Params& p, MatX3d& V, MatX3i& F) {
  // a wall in the xz plane (y in [0, wall]) with a ledge along its whole width sticking out
  // towards -y, its top at `ledge_height`: the top is concave at the wall, convex at the front
  const double w = p.at("width"), t = p.at("wall"), h = p.at("height");
  const double d = p.at("ledge_depth"), lt = p.at("ledge_thickness"), lh = p.at("ledge_height");
  if (!(lt < lh && lh < h)) {
    throw std::invalid_argument("need ledge_thickness < ledge_height < height");
  }
  box_union({box(-w / 2, 0, 0, w / 2, t, h), box(-w / 2, -d, lh - lt, w / 2, 0, lh)}, V, F);
}

void build_mug(const Params& p, MatX3d& V, MatX3i& F) {
  // a thick-walled cup (surface of revolution) with a square-section handle: genus 1
  const double r = p.at("radius"), h = p.at("height"), w = p.at("wall"), fb = p.at("bottom");
  const double z1 = p.at("handle_low"), z2top = p.at("handle_high"), dh = p.at("handle_size");
  const int n = count(p, "segments", 8);
  const double z2 = z2top - dh;
  if (w >= r || fb >= h || !(0 < z1 && z1 + dh < z2 && z2top < h)) {
    throw std::invalid_argument(
        "need wall < radius, bottom < height, "
        "0 < handle_low < handle_high - 2 handle_size, handle_high < height");
  }

  // body: outer wall with rings at the handle's ends, rim, inner wall, inner floor
  const std::vector<Eigen::Vector2d> profile = {{0, 0},      {r, 0},       {r, z1}, {r, z1 + dh},
                                                {r, z2},     {r, z2 + dh}, {r, h},  {r - w, h},
                                                {r - w, fb}, {0, fb}};
  std::vector<int32_t> ring;
  MatX3d Vb;
  MatX3i Fb;
  revolve(profile, n, Vb, Fb, ring);

  // the two wall quads of segment 0 where the handle joins, corners in sweep order
  const std::array<int32_t, 4> q_start = {ring[2] + 0, ring[2] + 1, ring[3] + 1, ring[3] + 0};
  const std::array<int32_t, 4> q_end = {ring[5] + 0, ring[5] + 1, ring[4] + 1, ring[4] + 0};
  auto in_quad = [](const std::array<int32_t, 4>& q, const Eigen::Vector3i& f) {
    return std::all_of(f.data(), f.data() + 3,
                       [&](int32_t v) { return std::find(q.begin(), q.end(), v) != q.end(); });
  };

  // handle: square rings swept along a half circle bulging out along +x
  const int steps = 12;
  const double a = r * std::sin(std::numbers::pi / n);
  const double b = dh / 2;
  const double xc = r * std::cos(std::numbers::pi / n);
  const double z_lo = z1 + b;
  const double z_hi = z2 + b;
  const double rho = (z_hi - z_lo) / 2;
  const double zc = (z_hi + z_lo) / 2;
  std::vector<Eigen::Vector3d> points;
  for (Eigen::Index v = 0; v < Vb.rows(); ++v) {
    points.push_back(Vb.row(v).transpose());
  }
  std::vector<std::array<int32_t, 4>> rings = {q_start};
  const int sy[4] = {-1, 1, 1, -1};
  const int sv[4] = {-1, -1, 1, 1};
  for (int s = 1; s < steps; ++s) {
    const double phi = std::numbers::pi * s / steps;
    const Eigen::Vector3d c(xc + rho * std::sin(phi), 0, zc - rho * std::cos(phi));
    const Eigen::Vector3d v_dir(-std::sin(phi), 0, std::cos(phi));
    std::array<int32_t, 4> ids;
    for (int j = 0; j < 4; ++j) {
      ids[size_t(j)] = int32_t(points.size());
      points.push_back(c + sy[j] * a * Eigen::Vector3d::UnitY() + sv[j] * b * v_dir);
    }
    rings.push_back(ids);
  }
  rings.push_back(q_end);

  // faces: the body less the two joint quads, then the tube's walls
  std::vector<Eigen::Vector3i> tris;
  for (Eigen::Index f = 0; f < Fb.rows(); ++f) {
    const Eigen::Vector3i t = Fb.row(f).transpose();
    if (!in_quad(q_start, t) && !in_quad(q_end, t)) {
      tris.push_back(t);
    }
  }
  for (size_t s = 0; s + 1 < rings.size(); ++s) {
    for (int j = 0; j < 4; ++j) {
      const int j1 = (j + 1) % 4;
      const int32_t p0 = rings[s][size_t(j)], p1 = rings[s][size_t(j1)];
      const int32_t p2 = rings[s + 1][size_t(j1)], p3 = rings[s + 1][size_t(j)];
      tris.emplace_back(p0, p1, p2);
      tris.emplace_back(p0, p2, p3);
    }
  }
  V.resize(Eigen::Index(points.size()), 3);
  for (size_t k = 0; k < points.size(); ++k) {
    V.row(Eigen::Index(k)) = points[k].transpose();
  }
  F.resize(Eigen::Index(tris.size()), 3);
  for (size_t t = 0; t < tris.size(); ++t) {
    F.row(Eigen::Index(t)) = tris[t].transpose();
  }
}

struct Entry {
  GeneratorInfo info;
  Builder build;
};

const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries = {
      {{"cube", "cube of side `side` (6 faces, 12 triangles)", {{"side", 0.1}}}, build_cube},
      {{"box", "box x by y by z", {{"x", 0.2}, {"y", 0.1}, {"z", 0.05}}}, build_box},
      {{"l_shape",
        "L-shaped prism: a foot along +x and an upright at its end, extruded along y",
        {{"foot", 0.2}, {"height", 0.15}, {"thickness", 0.03}, {"depth", 0.05}}},
       build_l_shape},
      {{"open_tray",
        "tray: a floor and four walls of thickness `wall`, open at the top",
        {{"x", 0.3}, {"y", 0.2}, {"z", 0.05}, {"wall", 0.01}}},
       build_open_tray},
      {{"cylinder",
        "cylinder as a prism on a regular `segments`-gon",
        {{"radius", 0.04}, {"height", 0.1}, {"segments", 32}}},
       build_cylinder},
      {{"table",
        "table: a top slab on four square legs (one watertight solid)",
        {{"x", 1.2}, {"y", 0.8}, {"height", 0.75}, {"top", 0.04}, {"leg", 0.05}, {"inset", 0.05}}},
       build_table},
      {{"four_legged",
        "animal-like figure: a body on four legs with a head at the front (+x)",
        {{"body_x", 0.2},
         {"body_y", 0.08},
         {"body_z", 0.06},
         {"leg", 0.02},
         {"leg_height", 0.06},
         {"head", 0.05}}},
       build_four_legged},
      {{"mug",
        "mug: thick-walled cup with a square-section handle on +x (genus 1)",
        {{"radius", 0.04},
         {"height", 0.1},
         {"wall", 0.005},
         {"bottom", 0.008},
         {"handle_low", 0.025},
         {"handle_high", 0.075},
         {"handle_size", 0.01},
         {"segments", 32}}},
       build_mug},
      {{"bar_on_posts",
        "horizontal bar along x on two square posts (for hanging)",
        {{"length", 0.6}, {"bar", 0.02}, {"height", 0.3}, {"post", 0.02}}},
       build_bar_on_posts},
      {{"shelf",
        "shelf: two side panels and `levels` boards, lowest on the floor",
        {{"width", 0.8},
         {"depth", 0.3},
         {"height", 1.2},
         {"levels", 4},
         {"board", 0.02},
         {"side", 0.02}}},
       build_shelf},
      {{"plate_with_hole",
        "square plate with a square hole through its centre (genus 1)",
        {{"size", 0.3}, {"hole", 0.1}, {"thickness", 0.02}}},
       build_plate_with_hole},
      {{"wall_ledge",
        "wall along x with a ledge along its width, sticking out towards -y",
        {{"width", 0.6},
         {"wall", 0.05},
         {"height", 0.6},
         {"ledge_depth", 0.05},
         {"ledge_thickness", 0.02},
         {"ledge_height", 0.3}}},
       build_wall_ledge},
      {{"tilted_plane",
        "thin slab turned by `angle` degrees about x, lowest point on z = 0",
        {{"x", 0.6}, {"y", 0.4}, {"thickness", 0.01}, {"angle", 15}}},
       build_tilted_plane},
  };
  return entries;
}

}  // namespace

const std::vector<GeneratorInfo>& generators() {
  static const std::vector<GeneratorInfo> infos = [] {
    std::vector<GeneratorInfo> out;
    for (const Entry& e : registry()) {
      out.push_back(e.info);
    }
    return out;
  }();
  return infos;
}

GeneratedModel generate(const std::string& spec) {
  // NAME[:key=value,...]
  const size_t colon = spec.find(':');
  const std::string name = spec.substr(0, colon);
  const auto entry = std::find_if(registry().begin(), registry().end(),
                                  [&](const Entry& e) { return e.info.name == name; });
  if (entry == registry().end()) {
    std::string known;
    for (const Entry& e : registry()) {
      known += (known.empty() ? "" : ", ") + e.info.name;
    }
    throw std::invalid_argument("unknown generated model '" + name + "' (known: " + known + ")");
  }
  Params params = entry->info.defaults;
  if (colon != std::string::npos) {
    std::string rest = spec.substr(colon + 1);
    size_t start = 0;
    while (start <= rest.size()) {
      const size_t comma = std::min(rest.find(',', start), rest.size());
      const std::string item = rest.substr(start, comma - start);
      const size_t eq = item.find('=');
      const std::string key = item.substr(0, eq);
      if (eq == std::string::npos || !params.count(key)) {
        throw std::invalid_argument("'" + item + "' is not key=value with a key of " + name);
      }
      double value = 0;
      const std::string text = item.substr(eq + 1);
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value) ||
          value < 0) {
        throw std::invalid_argument("value of " + key + " must be a finite number >= 0, not '" +
                                    item.substr(eq + 1) + "'");
      }
      params[key] = value;
      start = comma + 1;
    }
  }
  for (const auto& [key, value] : params) {
    if (value <= 0 && key != "angle" && key != "inset") {
      throw std::invalid_argument(key + " must be positive");
    }
  }

  // build, then wind every closed surface outward
  GeneratedModel out;
  out.name = spec;
  entry->build(params, out.V, out.F);
  const FaceAdjacency adjacency = face_adjacency(out.F, out.V.rows());
  orient_faces(out.V, out.F, adjacency);
  return out;
}

}  // namespace plinth::gen
