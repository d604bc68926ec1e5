// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/sweep_spec_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <set>

#include "engine/datasets_path.h"
#include "engine/error.h"
#include "engine/file_bytes.h"
#include "engine/robot_setup.h"

namespace plinth {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// reads the nodes of one spec, each error naming the file and the key
class SpecReader {
 public:
  SpecReader(std::string name, std::filesystem::path folder)
      : name_(std::move(name)), folder_(std::move(folder)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw InputError(name_, key + ": " + problem);
  }

  [[noreturn]] void fail_file(const std::string& problem) const {
    throw InputError(name_, problem);
  }

  // a map whose keys are all among `allowed`, each once
  void keys(const YAML::Node& node, const std::string& key,
            const std::set<std::string>& allowed) const {
    if (!node.IsMap()) {
      fail(key.empty() ? "the spec" : key, "must be a map of keys");
    }
    std::set<std::string> seen;
    for (const auto& entry : node) {
      if (!entry.first.IsScalar()) {
        fail(key.empty() ? "the spec" : key, "has a key that is not a word (a list or a map)");
      }
      const std::string k = entry.first.Scalar();
      if (!seen.insert(k).second) {
        fail(join(key, k), "given twice");
      }
      if (!allowed.count(k)) {
        std::string known;
        for (const std::string& a : allowed) {
          known += (known.empty() ? "" : ", ") + a;
        }
        fail(join(key, k), "unknown key (known here: " + known + ")");
      }
    }
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) {
      fail(key, "must be a text");
    }
    return node.Scalar();
  }

  double number(const YAML::Node& node, const std::string& key) const {
    double v = 0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
      fail(key, "must be a finite number");
    }
    return v;
  }

  double positive(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (!(v > 0)) {
      fail(key, "must be a positive number");
    }
    return v;
  }

  double non_negative(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (!(v >= 0)) {
      fail(key, "must be a number from 0");
    }
    return v;
  }

  int64_t whole(const YAML::Node& node, const std::string& key, int64_t lo, int64_t hi) const {
    const double v = number(node, key);
    if (v != std::floor(v) || v < double(lo) || v > double(hi)) {
      fail(key, "must be a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
    }
    return int64_t(v);
  }

  bool boolean(const YAML::Node& node, const std::string& key) const {
    bool v = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) {
      fail(key, "must be true or false");
    }
    return v;
  }

  std::vector<double> numbers(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence()) {
      fail(key, "must be a list of numbers");
    }
    std::vector<double> out;
    for (size_t k = 0; k < node.size(); ++k) {
      out.push_back(number(node[k], key + "[" + std::to_string(k) + "]"));
    }
    return out;
  }

  Eigen::Vector3d point(const YAML::Node& node, const std::string& key) const {
    const std::vector<double> v = numbers(node, key);
    if (v.size() != 3) {
      fail(key, "must be a point [X, Y, Z]");
    }
    return {v[0], v[1], v[2]};
  }

  std::vector<Eigen::Vector3d> points(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() == 0) {
      fail(key, "must be a list of points [[X, Y, Z], ...]");
    }
    std::vector<Eigen::Vector3d> out;
    for (size_t k = 0; k < node.size(); ++k) {
      out.push_back(point(node[k], key + "[" + std::to_string(k) + "]"));
    }
    return out;
  }

  Eigen::Isometry3d pose(const YAML::Node& node, const std::string& key,
                         const std::vector<size_t>& allowed) const {
    try {
      return pose_from_numbers(numbers(node, key), allowed, key);
    } catch (const std::invalid_argument& e) {
      throw InputError(name_, e.what());
    }
  }

  // a path: ${NAME} expanded, relative to the spec's folder; gen: models as they are
  std::string path(const YAML::Node& node, const std::string& key) const {
    const std::string raw = text(node, key);
    if (raw.rfind("gen:", 0) == 0) {
      return raw;
    }
    std::string out;
    for (size_t at = 0; at < raw.size();) {
      const size_t open = raw.find("${", at);
      if (open == std::string::npos) {
        out += raw.substr(at);
        break;
      }
      const size_t close = raw.find('}', open);
      if (close == std::string::npos) {
        fail(key, "'" + raw + "' opens ${ without closing it");
      }
      out += raw.substr(at, open - at);
      const std::string var = raw.substr(open + 2, close - open - 2);
      const char* value = std::getenv(var.c_str());
      if (value != nullptr) {
        out += value;
      } else if (var == "PLINTH_DATASETS" && shared_datasets()) {
        out += shared_datasets()->string();
      } else {
        fail(key, "'" + raw + "' names ${" + var + "}, which is not set");
      }
      at = close + 1;
    }
    const std::filesystem::path p(out);
    return p.is_absolute() ? out : (folder_ / p).lexically_normal().string();
  }

  static std::string join(const std::string& key, const std::string& k) {
    return key.empty() ? k : key + "." + k;
  }

 private:
  std::string name_;
  std::filesystem::path folder_;
};

// scale or longest_side of a model entry
void read_scale(const SpecReader& r, const YAML::Node& node, const std::string& key,
                LoadOptions& load) {
  if (node["scale"] && node["longest_side"]) {
    r.fail(key, "give scale or longest_side, not both");
  }
  if (node["scale"]) {
    load.scale = r.positive(node["scale"], key + ".scale");
  }
  if (node["longest_side"]) {
    load.longest_side = r.positive(node["longest_side"], key + ".longest_side");
  }
}

// a list of models: a sequence of at least one entry, or an error naming `key`
void check_model_list(const SpecReader& r, const YAML::Node& list, const std::string& key) {
  if (!list.IsSequence() || list.size() == 0) {
    r.fail(key, "must be a list of at least one model");
  }
}

// the models an entry's source names (a glob's matches, a folder's files unless folders are
// scenes), each a copy of `base`, appended to `out`
void append_expanded(const SpecReader& r, const std::string& key, const std::string& source,
                     bool folders_are_scenes, const SweepModel& base,
                     std::vector<SweepModel>& out) {
  std::vector<std::string> sources;
  try {
    sources = expand_model_paths({source}, folders_are_scenes);
  } catch (const InputError& e) {
    r.fail(key, e.what());
  }
  for (const std::string& s : sources) {
    SweepModel m = base;
    m.source = s;
    out.push_back(std::move(m));
  }
}

// the objects: each entry a path (glob, folder, gen:) or a map with its own options
std::vector<SweepModel> read_objects(const SpecReader& r, const YAML::Node& list,
                                     const LoadOptions& load) {
  check_model_list(r, list, "objects");
  std::vector<SweepModel> out;
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string key = "objects[" + std::to_string(k) + "]";
    const YAML::Node& node = list[k];
    SweepModel base;
    base.load = load;
    std::string source;
    if (node.IsScalar()) {
      source = r.path(node, key);
    } else {
      r.keys(node, key, {"path", "scale", "longest_side", "contacts", "grasp"});
      if (!node["path"]) {
        r.fail(key, "needs a path");
      }
      source = r.path(node["path"], key + ".path");
      read_scale(r, node, key, base.load);
      if (node["contacts"]) {
        base.contact_points_O = r.points(node["contacts"], key + ".contacts");
      }
      if (node["grasp"]) {
        base.X_OT = r.pose(node["grasp"], key + ".grasp", {6});
      }
    }
    // a glob or folder: every model it names, with the entry's options
    append_expanded(r, key, source, false, base, out);
  }
  return out;
}

ClickSet read_clicks(const SpecReader& r, const YAML::Node& node, const std::string& key);

// the environments: paths (a folder is one scene), or maps: a path with a scale, or a scene
// composed of posed parts
std::vector<SweepModel> read_envs(const SpecReader& r, const YAML::Node& list,
                                  const LoadOptions& load) {
  check_model_list(r, list, "environments");
  std::vector<SweepModel> out;
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string key = "environments[" + std::to_string(k) + "]";
    const YAML::Node& node = list[k];
    SweepModel base;
    base.load = load;
    std::string source;
    if (node.IsScalar()) {
      source = r.path(node, key);
    } else {
      r.keys(node, key, {"path", "scale", "longest_side", "name", "scene", "clicks"});
      if (node["clicks"]) {
        base.clicks = read_clicks(r, node["clicks"], key + ".clicks");
      }
      read_scale(r, node, key, base.load);
      if (node["path"] && node["scene"]) {
        r.fail(key, "give a path or a scene, not both");
      }
      if (node["scene"]) {
        // the parts, each a path with a pose and a scale
        const YAML::Node& parts = node["scene"];
        if (!parts.IsSequence() || parts.size() == 0) {
          r.fail(key + ".scene", "must be a list of at least one part");
        }
        for (size_t p = 0; p < parts.size(); ++p) {
          const std::string pkey = key + ".scene[" + std::to_string(p) + "]";
          r.keys(parts[p], pkey, {"path", "pose", "scale"});
          if (!parts[p]["path"]) {
            r.fail(pkey, "needs a path");
          }
          ScenePart part;
          part.source = r.path(parts[p]["path"], pkey + ".path");
          if (parts[p]["pose"]) {
            part.X_WP = r.pose(parts[p]["pose"], pkey + ".pose", {3, 4, 6});
          }
          if (parts[p]["scale"]) {
            part.scale = r.positive(parts[p]["scale"], pkey + ".scale");
          }
          base.parts.push_back(std::move(part));
        }
        base.source = node["name"] ? r.text(node["name"], key + ".name") : "scene " + key;
        out.push_back(std::move(base));
        continue;
      }
      if (!node["path"]) {
        r.fail(key, "needs a path or a scene");
      }
      if (node["name"]) {
        r.fail(key + ".name", "names a composed scene only");
      }
      source = r.path(node["path"], key + ".path");
    }
    append_expanded(r, key, source, true, base, out);
  }
  return out;
}

// the clicks: the command line's text, or a map (grid with a region, random with a seed,
// points)
ClickSet read_clicks(const SpecReader& r, const YAML::Node& node, const std::string& key) {
  if (node.IsScalar()) {
    try {
      return parse_click_set(node.Scalar());
    } catch (const std::invalid_argument& e) {
      r.fail(key, e.what());
    }
  }
  r.keys(node, key, {"grid", "region", "random", "seed", "points", "max_slope"});
  const int kinds = int(bool(node["grid"])) + int(bool(node["random"])) + int(bool(node["points"]));
  if (kinds != 1) {
    r.fail(key, "give one of grid, random or points");
  }
  ClickSet set;
  if (node["grid"]) {
    set.kind = ClickSet::Kind::kGrid;
    set.spacing = r.positive(node["grid"], key + ".grid");
    if (set.spacing < 1e-3) {
      r.fail(key + ".grid", "the spacing must be at least 1 mm");
    }
  } else if (node["random"]) {
    set.kind = ClickSet::Kind::kRandom;
    set.count = int(r.whole(node["random"], key + ".random", 1, 1000000));
  } else {
    set.kind = ClickSet::Kind::kPoints;
    set.points = r.points(node["points"], key + ".points");
  }
  if (node["seed"]) {
    if (!node["random"]) {
      r.fail(key + ".seed", "seeds random clicks only");
    }
    set.seed = uint64_t(r.whole(node["seed"], key + ".seed", 0, int64_t(1) << 53));
  }
  if (node["region"]) {
    if (!node["grid"]) {
      r.fail(key + ".region", "bounds a grid only");
    }
    r.keys(node["region"], key + ".region", {"min", "max"});
    if (!node["region"]["min"] || !node["region"]["max"]) {
      r.fail(key + ".region", "needs min and max");
    }
    const Eigen::Vector3d lo = r.point(node["region"]["min"], key + ".region.min"),
                          hi = r.point(node["region"]["max"], key + ".region.max");
    if (!(lo.array() < hi.array()).all()) {
      r.fail(key + ".region", "min must lie below max on every axis");
    }
    set.region = Eigen::AlignedBox3d(lo, hi);
  }
  if (node["max_slope"]) {
    const double deg = r.number(node["max_slope"], key + ".max_slope");
    if (!(deg >= 0 && deg < 90)) {
      r.fail(key + ".max_slope", "must be degrees from 0 to below 90");
    }
    set.max_slope = deg * kDegree;
  }
  return set;
}

// the placement thresholds
void read_placement(const SpecReader& r, const YAML::Node& node, PlacementOptions& o) {
  r.keys(node, "placement",
         {"yaw_steps", "all", "clearance", "full_support", "gravity", "min_margin", "min_tip_angle",
          "friction", "lift_margin", "click_radius", "click_tolerance", "inclusion_tolerance",
          "contacts", "time_limit"});
  if (node["time_limit"]) {
    o.time_limit_s = r.positive(node["time_limit"], "placement.time_limit");
  }
  if (node["yaw_steps"]) {
    o.yaw_steps = int(r.whole(node["yaw_steps"], "placement.yaw_steps", 1, 360));
  }
  if (node["all"]) {
    o.all = r.boolean(node["all"], "placement.all");
  }
  if (node["clearance"]) {
    o.clearance = r.boolean(node["clearance"], "placement.clearance");
  }
  if (node["full_support"]) {
    o.full_support = r.boolean(node["full_support"], "placement.full_support");
  }
  if (node["gravity"]) {
    o.gravity_W = r.point(node["gravity"], "placement.gravity");
    if (!(o.gravity_W.norm() > 0)) {
      r.fail("placement.gravity", "must not be zero");
    }
  }
  if (node["min_margin"]) {
    o.min_margin = r.number(node["min_margin"], "placement.min_margin");
  }
  if (node["min_tip_angle"]) {
    o.min_tip_angle = r.non_negative(node["min_tip_angle"], "placement.min_tip_angle") * kDegree;
  }
  if (node["friction"]) {
    o.friction = r.non_negative(node["friction"], "placement.friction");
  }
  if (node["lift_margin"]) {
    o.lift_margin = r.non_negative(node["lift_margin"], "placement.lift_margin");
  }
  if (node["click_radius"]) {
    o.click_radius = r.non_negative(node["click_radius"], "placement.click_radius");
  }
  if (node["click_tolerance"]) {
    o.click_tolerance = r.positive(node["click_tolerance"], "placement.click_tolerance");
  }
  if (node["inclusion_tolerance"]) {
    o.inclusion_tolerance =
        r.non_negative(node["inclusion_tolerance"], "placement.inclusion_tolerance");
    if (o.inclusion_tolerance > 1) {
      r.fail("placement.inclusion_tolerance", "must be a fraction from 0 to 1");
    }
  }
  if (node["contacts"]) {
    o.contact_points_O = r.points(node["contacts"], "placement.contacts");
  }
}

// the robot: its URDF and links, base, default grasp, lift and map
RobotSetup read_robot(const SpecReader& r, const YAML::Node& node) {
  r.keys(node, "robot",
         {"urdf", "base_link", "tool_link", "base", "grasp", "preplace_lift", "reach_map"});
  if (!node["urdf"]) {
    r.fail("robot", "needs urdf");
  }
  RobotSetup robot;
  robot.urdf = r.path(node["urdf"], "robot.urdf");
  robot.base_name = "robot.base";
  robot.grasp_name = "robot.grasp";
  if (node["base_link"]) {
    robot.base_link = r.text(node["base_link"], "robot.base_link");
  }
  if (node["tool_link"]) {
    robot.tool_link = r.text(node["tool_link"], "robot.tool_link");
  }
  if (node["base"]) {
    robot.base = r.numbers(node["base"], "robot.base");
  }
  if (node["grasp"]) {
    robot.grasp = r.numbers(node["grasp"], "robot.grasp");
  }
  if (node["preplace_lift"]) {
    robot.preplace_lift = r.non_negative(node["preplace_lift"], "robot.preplace_lift");
  }
  if (node["reach_map"]) {
    const std::string map = r.text(node["reach_map"], "robot.reach_map");
    robot.reach_map = map == "auto" ? map : r.path(node["reach_map"], "robot.reach_map");
  }
  return robot;
}

// the options every model is loaded with
LoadOptions read_load(const SpecReader& r, const YAML::Node& node) {
  r.keys(node, "load",
         {"weld_tolerance", "parts", "strict", "max_triangles", "max_vertices", "max_memory"});
  LoadOptions load;
  if (node["max_triangles"]) {
    load.max_triangles = r.whole(node["max_triangles"], "load.max_triangles", 1, int64_t(1) << 40);
  }
  if (node["max_vertices"]) {
    load.max_vertices = r.whole(node["max_vertices"], "load.max_vertices", 1, int64_t(1) << 40);
  }
  if (node["max_memory"]) {
    // GiB
    load.max_memory = int64_t(r.positive(node["max_memory"], "load.max_memory") * double(1 << 30));
  }
  if (node["weld_tolerance"]) {
    load.weld_tolerance = r.non_negative(node["weld_tolerance"], "load.weld_tolerance");
  }
  if (node["parts"]) {
    const std::string parts = r.text(node["parts"], "load.parts");
    if (parts != "merge" && parts != "keep") {
      r.fail("load.parts", "must be merge or keep");
    }
    load.parts = parts == "merge" ? PartMode::kMerge : PartMode::kKeep;
  }
  if (node["strict"]) {
    load.strict = r.boolean(node["strict"], "load.strict");
  }
  return load;
}

}  // namespace

namespace {
// the spec from its parsed YAML
SweepSpecFile read_spec(const SpecReader& r, const YAML::Node& root);
}  // namespace

SweepSpecFile parse_sweep_spec(const std::string& yaml, const std::string& name,
                               const std::filesystem::path& folder) {
  const SpecReader r(name, folder);
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(name, "not valid YAML: line " + std::to_string(e.mark.line + 1) + ", column " +
                               std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  try {
    return read_spec(r, root);
  } catch (const YAML::Exception& e) {
    // a shape the reader did not foresee still names the file and the place
    throw InputError(name, "line " + std::to_string(e.mark.line + 1) + ", column " +
                               std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

namespace {
SweepSpecFile read_spec(const SpecReader& r, const YAML::Node& root) {
  r.keys(root, "",
         {"objects", "environments", "clicks", "robot", "placement", "load", "cache", "batch",
          "threads", "output"});
  for (const char* required : {"objects", "environments"}) {
    if (!root[required]) {
      r.fail(required, "missing (the spec must list its " + std::string(required) + ")");
    }
  }
  SweepSpecFile file;
  SweepSpec& spec = file.spec;
  // the models, each with the shared load options and its own
  const LoadOptions load = root["load"] ? read_load(r, root["load"]) : LoadOptions{};
  spec.objects = read_objects(r, root["objects"], load);
  spec.envs = read_envs(r, root["environments"], load);
  if (root["clicks"]) {
    spec.clicks = read_clicks(r, root["clicks"], "clicks");
  }
  if (root["placement"]) {
    read_placement(r, root["placement"], spec.place);
  }
  if (root["cache"]) {
    spec.cache_dir = r.path(root["cache"], "cache");
  }
  if (root["batch"]) {
    spec.batch = int(r.whole(root["batch"], "batch", 1, 1000000));
  }
  if (root["threads"]) {
    file.threads = int(r.whole(root["threads"], "threads", 1, 1024));
  }
  // the robot, read now so that a bad URDF or map fails before any job
  if (root["robot"]) {
    const RobotSetup robot = read_robot(r, root["robot"]);
    try {
      spec.place.reach = reach_options(robot, spec.cache_dir);
    } catch (const std::invalid_argument& e) {
      r.fail_file(e.what());
    }
  }
  for (const SweepModel& m : spec.objects) {
    if (m.X_OT && !root["robot"]) {
      r.fail("objects", "a grasp is given but no robot holds it (add robot)");
    }
  }
  // the outputs
  if (root["output"]) {
    r.keys(root["output"], "output", {"db", "csv", "jsonl"});
    if (root["output"]["db"]) {
      file.db = r.path(root["output"]["db"], "output.db");
    }
    if (root["output"]["csv"]) {
      file.csv = r.path(root["output"]["csv"], "output.csv");
    }
    if (root["output"]["jsonl"]) {
      file.jsonl = r.path(root["output"]["jsonl"], "output.jsonl");
    }
  }
  return file;
}
}  // namespace

SweepSpecFile read_sweep_spec(const std::filesystem::path& path) {
  const std::string bytes = read_file_bytes(path.string());
  return parse_sweep_spec(bytes, path.string(), path.parent_path());
}

}  // namespace plinth
