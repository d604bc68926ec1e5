// SPDX-License-Identifier: GPL-3.0-or-later
// plinth's command line: parses, calls the engine, prints. Exit codes: 0 success, 2 bad input
// (a file or an argument), 1 an internal failure.
#include <tbb/task_arena.h>

#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "datasets/generated/generated_models.h"
#include "engine/cli/demo.h"
#include "engine/cli/heatmap_command.h"
#include "engine/cli/sweep_command.h"
#include "engine/clusters.h"
#include "engine/datasets_path.h"
#include "engine/error.h"
#include "engine/file_bytes.h"
#include "engine/model.h"
#include "engine/model_summary.h"
#include "engine/physics_referee.h"
#include "engine/placement.h"
#include "engine/placement_summary.h"
#include "engine/process_memory.h"
#include "engine/reach_map_check.h"
#include "engine/reach_map_file.h"
#include "engine/render.h"
#include "engine/report.h"
#include "engine/result_store.h"
#include "engine/robot.h"
#include "engine/robot_setup.h"
#include "engine/scene_export.h"
#include "engine/sweep.h"
#include "engine/sweep_spec_file.h"
#include "engine/validation.h"

namespace {

// --scale and --longest-side, under a prefix for commands that read two models
void add_scale_options(CLI::App* cmd, plinth::LoadOptions& o, const std::string& prefix,
                       const std::string& which) {
  auto* scale = cmd->add_option("--" + prefix + "scale", o.scale,
                                "Multiply the " + which + "file's coordinates by this")
                    ->check(CLI::PositiveNumber);
  cmd->add_option("--" + prefix + "longest-side", o.longest_side,
                  "Scale so the " + which +
                      "bounding box's longest side is this many metres (unitless models such as "
                      "PSB's)")
      ->check(CLI::PositiveNumber)
      ->excludes(scale);
}

// the options every command that reads models takes (with_scale: --scale, --longest-side too)
void add_load_options(CLI::App* cmd, plinth::LoadOptions& o, bool with_scale = true) {
  if (with_scale) {
    add_scale_options(cmd, o, "", "");
  }
  cmd->add_option("--weld-tolerance", o.weld_tolerance,
                  "Weld vertices closer than this, metres (default: 1e-6 of the bounding-box "
                  "diagonal)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--parts", o.parts, "merge: one mesh welded across parts; keep: parts apart")
      ->transform(CLI::CheckedTransformer(std::map<std::string, plinth::PartMode>{
          {"merge", plinth::PartMode::kMerge}, {"keep", plinth::PartMode::kKeep}}));
  cmd->add_flag("--strict", o.strict,
                "A face that lists a vertex twice is an error (by default it is dropped and "
                "counted)");
  cmd->add_option("--max-triangles", o.max_triangles,
                  "A model with more triangles is an error, before repair")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-vertices", o.max_vertices,
                  "A model with more vertices is an error, before repair")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-memory", o.max_memory,
                  "A model that needs more memory than this (such as 16G) is an error, before "
                  "repair (1,500 bytes per triangle; default: 3/4 of the machine's memory)")
      ->transform(CLI::AsSizeValue(false))
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-edge", o.grid.max_edge,
                  "Point clouds: drop grid triangles with an edge longer than this, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-depth-jump", o.grid.max_depth_jump,
                  "Point clouds: drop grid triangles whose corners' ranges differ by more than "
                  "this fraction of the nearest")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

// the options of commands that read objects and environments: --cache, each side's scale, and
// the load options (shared by both)
void add_object_env_options(CLI::App* cmd, plinth::LoadOptions& object_load,
                            plinth::LoadOptions& load, std::string& cache_dir,
                            const std::string& objects, const std::string& envs) {
  cmd->add_option("--cache", cache_dir,
                  "Folder caching clustered models and referee pieces (default $PLINTH_CACHE; "
                  "none when unset)");
  add_scale_options(cmd, object_load, "object-", objects);
  add_scale_options(cmd, load, "env-", envs);
  add_load_options(cmd, load, false);
}

// the search's options that plinth place and plinth heatmap share, with the robot's
struct SearchFlags {
  plinth::PlacementOptions place;
  std::array<double, 3> gravity = {0, 0, -1};
  std::vector<double> contacts;
  double tip_angle_deg = plinth::PlacementOptions().min_tip_angle * 180 / M_PI;
  std::string robot_path, base_link = "base_link", tool_link = "tool0";
  std::vector<double> robot_base, grasp;
  double preplace_lift = 0.10;
  std::string reach_map_path;

  // the options as the engine takes them: contacts, gravity, tip angle and the robot
  plinth::PlacementOptions options(const std::string& cache_dir) const {
    plinth::PlacementOptions o = place;
    if (contacts.size() % 3 != 0) {
      throw std::invalid_argument(
          "--contact takes points X,Y,Z: " + std::to_string(contacts.size()) + " numbers given");
    }
    for (size_t k = 0; k < contacts.size(); k += 3) {
      o.contact_points_O.emplace_back(contacts[k], contacts[k + 1], contacts[k + 2]);
    }
    o.gravity_W = Eigen::Vector3d(gravity[0], gravity[1], gravity[2]);
    o.min_tip_angle = tip_angle_deg * M_PI / 180;
    if (!robot_path.empty()) {
      // the arm, its base, the grasp and the map
      const plinth::RobotSetup robot{robot_path,    base_link,      tool_link, robot_base, grasp,
                                     preplace_lift, reach_map_path, "--base",  "--grasp"};
      o.reach = plinth::reach_options(robot, cache_dir);
    }
    return o;
  }
};

// the search's options of a command (SearchFlags)
void add_search_options(CLI::App* cmd, SearchFlags& f, bool with_clearance = true) {
  plinth::PlacementOptions& o = f.place;
  cmd->add_option("--contact", f.contacts,
                  "A point X,Y,Z on the object (its own frame) whose cluster is a contact "
                  "candidate; repeat for more (default: every cluster above the minimum area)")
      ->delimiter(',');
  cmd->add_option("--yaw-steps", o.yaw_steps, "Turns about the contact normal")
      ->check(CLI::Range(1, 360))
      ->capture_default_str();
  cmd->add_option("--gravity", f.gravity, "Direction of gravity X,Y,Z in the environment's frame")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_flag("--full-support", o.full_support,
                "Demand inclusion for convex-on-convex pairs too: no overhang");
  if (with_clearance) {
    cmd->add_flag("--no-clearance{false}", o.clearance,
                  "Skip the clearance of each placement (its costliest step; null in the JSON)");
  }
  cmd->add_option("--click-tolerance", o.click_tolerance,
                  "Largest distance of the click from the environment's surface, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--friction", o.friction,
                  "Friction coefficient: supports steeper than atan(friction) hold nothing")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--lift-margin", o.lift_margin,
                  "The collision test lifts the touching pose this far, metres")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--inclusion-tolerance", o.inclusion_tolerance,
                  "Fraction of the contained cluster's samples that may land off the other "
                  "(0: the paper's strict test)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--min-margin", o.min_margin,
                  "Smallest stability margin of a resting placement, metres")
      ->capture_default_str();
  cmd->add_option("--min-tip-angle", f.tip_angle_deg,
                  "Smallest angle a resting object must be tipped through to fall (margin seen "
                  "from its CoG), degrees; 0 admits a bottle on its side")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str();
  auto* robot = cmd->add_option(
      "--robot", f.robot_path,
      "A URDF file: every placement must be reachable by its arm (held at the placement and "
      "--preplace-lift above it)");
  cmd->add_option("--base-link", f.base_link, "The arm's base link in the URDF")
      ->needs(robot)
      ->capture_default_str();
  cmd->add_option("--tool-link", f.tool_link, "The arm's tool link in the URDF")
      ->needs(robot)
      ->capture_default_str();
  cmd->add_option("--base", f.robot_base,
                  "The arm base's pose in the environment: X,Y,Z[,YAW] (metres, degrees about "
                  "z)")
      ->delimiter(',')
      ->needs(robot);
  cmd->add_option("--grasp", f.grasp,
                  "The tool's pose in the object's frame: X,Y,Z,ROLL,PITCH,YAW (metres, degrees; "
                  "default: from above, over the CoG at the top of the object)")
      ->delimiter(',')
      ->needs(robot);
  cmd->add_option("--preplace-lift", f.preplace_lift,
                  "The pre-place pose: the placement lifted this far against gravity, metres")
      ->check(CLI::NonNegativeNumber)
      ->needs(robot)
      ->capture_default_str();
  cmd->add_option("--reach-map", f.reach_map_path,
                  "Answer the reach test from a reachability map, exact IK confirming only the "
                  "placements reported: FILE (from plinth reach-map --out) or 'auto' (the "
                  "robot's default map, kept in the --cache folder)")
      ->needs(robot);
}

// plinth reach-map: build (or read, or take from the cache) a map, check it, print it
int run_reach_map(const plinth::ReachMapSource& source, const std::string& inspect,
                  const std::string& out_path, const std::string& cache_dir, int check_poses,
                  uint64_t seed, const std::string& json_path) {
  if (inspect.empty() && source.urdf.empty()) {
    throw std::invalid_argument("reach-map needs --robot URDF (to build a map) or --inspect FILE");
  }
  // the map: read, from the cache, or built
  const auto start = std::chrono::steady_clock::now();
  plinth::ReachMapOptions options = source.options;
  plinth::CacheResult cached = plinth::CacheResult::kNone;
  const plinth::ReachMap map =
      !inspect.empty()
          ? plinth::read_reach_map(inspect, source.urdf.empty() ? nullptr : &source, &options)
          : plinth::cached_reach_map(source, out_path.empty() ? cache_dir : "", cached);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!out_path.empty()) {
    plinth::write_reach_map(out_path, map, source);
  }
  const std::string how = !inspect.empty()                      ? "read from " + inspect
                          : cached == plinth::CacheResult::kHit ? "read from the cache"
                                                                : "built";
  nlohmann::json j = {
      {"robot", source.urdf.empty() ? nlohmann::json() : nlohmann::json(source.urdf)},
      {"base_link", source.base_link},
      {"tool_link", source.tool_link},
      {"voxel", map.voxel},
      {"cells", map.cells},
      {"directions", 6 * map.direction_cells * map.direction_cells},
      {"rolls", map.rolls},
      {"key_offset", map.key_offset},
      {"missing", options.missing},
      {"bins", map.bins()},
      {"reached", map.reached_bins()},
      {"bytes", map.bits.size() * 8},
      {"samples", map.samples},
      {"rounds", map.rounds},
      {"last_round_new", map.missing},
      {"source", how},
      {"time_s", seconds},
      {"threads", tbb::this_task_arena::max_concurrency()}};
  std::printf(
      "map          %g m voxels, %d^3 cells, %d approach directions, %d roll%s; key point "
      "%g m behind the tool\n",
      map.voxel, map.cells, 6 * map.direction_cells * map.direction_cells, map.rolls,
      map.rolls == 1 ? " (the last joint turns the tool freely)" : "s", map.key_offset);
  std::printf("bins         %llu, %llu reached (%.1f%%); %.2f MB\n",
              static_cast<unsigned long long>(map.bins()),
              static_cast<unsigned long long>(map.reached_bins()),
              100.0 * double(map.reached_bins()) / double(map.bins()),
              double(map.bits.size() * 8) / 1e6);
  std::printf(
      "sampling     %llu joint samples in %d rounds; the last found new bins for %.4f%% "
      "of its samples\n",
      static_cast<unsigned long long>(map.samples), map.rounds, 100 * map.missing);
  std::printf("source       %s in %.2f s (%d threads)\n", how.c_str(), seconds,
              tbb::this_task_arena::max_concurrency());
  if (!out_path.empty()) {
    std::printf("written      %s\n", out_path.c_str());
  }
  // how well it answers for exact IK
  if (check_poses > 0) {
    const plinth::ArmKinematics arm(
        plinth::read_arm_chain(source.urdf, source.base_link, source.tool_link));
    const auto check_start = std::chrono::steady_clock::now();
    const plinth::ReachMapCheck c = plinth::check_reach_map(map, arm, check_poses, seed);
    const double check_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - check_start).count();
    std::printf(
        "check        %d hand poses: %.2f%% agree with exact IK (the map alone says yes "
        "%d, IK alone %d); %d reachable by IK; %.1f s\n",
        c.poses, 100.0 * c.agree / std::max(c.poses, 1), c.map_only, c.ik_only, c.reachable,
        check_s);
    j["check"] = {{"poses", c.poses},     {"agree", c.agree},         {"map_only", c.map_only},
                  {"ik_only", c.ik_only}, {"reachable", c.reachable}, {"seed", seed},
                  {"time_s", check_s}};
  }
  if (!json_path.empty()) {
    plinth::write_file_atomically(json_path, j.dump(2) + "\n");
  }
  return 0;
}

// --shard K/N, 1 <= K <= N, into the spec's 0-based shard
void parse_shard(const std::string& text, plinth::SweepSpec& spec) {
  int k = 0, n = 0;
  if (text.find('/') == std::string::npos || std::sscanf(text.c_str(), "%d/%d", &k, &n) != 2 ||
      k < 1 || k > n || std::to_string(k) + "/" + std::to_string(n) != text) {
    throw std::invalid_argument("--shard takes K/N with 1 <= K <= N: " + text);
  }
  spec.shard = k - 1;
  spec.shards = n;
}

}  // namespace

int main(int argc, char** argv) {
  plinth::keep_freed_memory();
  CLI::App app{
      "plinth: plans where a robot can set a grasped object down (Harada et al.'s object "
      "placement planner as a batch engine).\n\nA MODEL is a file (OFF, PLY, OBJ, STL, glTF/GLB, "
      "Collada and the other formats assimp reads; PCD point clouds) or a generated model "
      "gen:NAME[:key=value,...] (see `plinth models`).",
      "plinth"};
  app.set_version_flag("--version", std::string("plinth ") + PLINTH_VERSION);
  app.require_subcommand(1);

  // plinth info
  plinth::LoadOptions load;
  std::string model_path;
  bool json = false;
  std::string json_file;
  auto* info = app.add_subcommand("info",
                                  "Load and repair a model, print what it is and what "
                                  "was repaired");
  info->add_option("MODEL", model_path, "Model file or gen:NAME")->required();
  auto* json_flag = info->add_flag("--json", json, "Print JSON instead of text");
  info->add_option("--json-file", json_file, "Also write the JSON to this file")
      ->excludes(json_flag);
  add_load_options(info, load);

  // plinth cluster
  plinth::ClusterOptions cluster_options;
  double max_angle_deg = 30.0;
  std::string cluster_json;
  auto* cluster = app.add_subcommand(
      "cluster", "Cluster a model into planar regions with convexity and table-leg clusters");
  cluster->add_option("MODEL", model_path, "Model file or gen:NAME")->required();
  cluster
      ->add_option("--thickness", cluster_options.planar.thickness,
                   "Largest slab of a cluster along its normal, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cluster
      ->add_option("--max-angle", max_angle_deg,
                   "Largest angle between a face and its cluster's normal, degrees")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  cluster->add_option("--json", cluster_json, "Write the clusters as JSON to this file");
  std::string render_png;
  std::array<int, 2> render_size = {800, 600};
  cluster->add_option("--render", render_png,
                      "Write a picture of the clusters (each its own colour) to this PNG");
  cluster->add_option("--size", render_size, "Picture size: WIDTH HEIGHT in pixels")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  std::string cache_dir = std::getenv("PLINTH_CACHE") ? std::getenv("PLINTH_CACHE") : "";
  cluster->add_option("--cache", cache_dir,
                      "Folder caching clustered models by content and thresholds (default "
                      "$PLINTH_CACHE; none when unset)");
  add_load_options(cluster, load);

  // plinth place
  std::string object_path, env_path, place_json, export_path;
  std::array<double, 3> click{};
  SearchFlags search;
  plinth::PlacementOptions& place_options = search.place;
  plinth::LoadOptions object_load;
  auto* place = app.add_subcommand(
      "place",
      "Find where an object can be set down on an environment near a clicked point: stable, "
      "included, collision-free, ranked (the paper's Section V)");
  place->add_option("--object", object_path, "The object: model file or gen:NAME")->required();
  place->add_option("--env", env_path, "The environment: model file or gen:NAME")->required();
  place->add_option("--click", click, "The clicked point X,Y,Z on the environment, metres")
      ->delimiter(',')
      ->required();
  place->add_option("--json", place_json, "Write the result as JSON to this file");
  place->add_option("--export", export_path,
                    "Write the environment with the best placement (every one with --all) to "
                    "this .glb or .ply file");
  std::string place_render;
  place->add_option("--render", place_render,
                    "Write a picture of the best placement (every one with --all) on the "
                    "environment to this PNG file");
  bool validate = false;
  place->add_flag("--validate", validate,
                  "Drop each reported placement in Bullet for 2 s and say whether it stays "
                  "(within 10 mm and 10 degrees); both models as convex pieces (HACD, cached "
                  "with --cache)");
  place->add_flag("--all", place_options.all,
                  "Test every candidate and report every feasible placement (default: stop at "
                  "the first feasible one in rank order)");
  place
      ->add_option("--click-radius", place_options.click_radius,
                   "Also try the environment clusters within this distance of the click, metres")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  add_search_options(place, search);
  add_object_env_options(place, object_load, load, cache_dir, "object ", "environment ");

  // plinth heatmap
  std::string heatmap_object, heatmap_env, heatmap_png, heatmap_rejected_png, heatmap_json_path,
      heatmap_db, heatmap_value = "margin";
  std::vector<int> heatmap_size;
  std::optional<double> heatmap_level;
  int heatmap_threads = 0;
  SearchFlags heatmap_search;
  plinth::HeatmapOptions heatmap_options;
  plinth::LoadOptions heatmap_object_load;
  auto* heatmap = app.add_subcommand(
      "heatmap",
      "Map where an object can go on an environment seen from above (or on one of its "
      "levels): a grid of clicks through the batch engine, each cell coloured by its best "
      "placement, and a second map of the test that rejected each cell");
  heatmap->add_option("--object", heatmap_object, "The object: model file or gen:NAME")->required();
  heatmap->add_option("--env", heatmap_env, "The environment: model file or gen:NAME")->required();
  heatmap->add_option("--png", heatmap_png, "Write the value map to this PNG file")->required();
  heatmap->add_option("--rejected-png", heatmap_rejected_png,
                      "Write the map of rejecting tests here (default: the --png name with "
                      "-rejected before .png)");
  heatmap->add_option("--json", heatmap_json_path, "Write the grid's values as JSON to this file");
  heatmap->add_option("--resolution", heatmap_options.resolution, "A cell's side, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  heatmap->add_option("--level", heatmap_level,
                      "The view of the supporting level nearest this height, metres (a shelf's "
                      "board: cut under the level above it)");
  std::vector<double> heatmap_region;
  heatmap
      ->add_option("--region", heatmap_region,
                   "Map only this part of the view: X0,Y0,X1,Y1 along its axes (x and y when "
                   "gravity is -z), metres")
      ->delimiter(',')
      ->expected(4);
  heatmap
      ->add_option("--value", heatmap_value,
                   "margin: the best placement's stability margin; yaws: the number of feasible "
                   "poses (contact and yaw) at the cell")
      ->check(CLI::IsMember({"margin", "yaws"}))
      ->capture_default_str();
  heatmap
      ->add_option("--size", heatmap_size,
                   "Picture size: WIDTH [HEIGHT] in pixels (default 800, the height from the "
                   "map's aspect)")
      ->expected(1, 2);
  heatmap->add_option("--db", heatmap_db,
                      "Keep the cells in this result store, so a rerun resumes (default: a "
                      "temporary one)");
  heatmap->add_option("--threads", heatmap_threads, "Worker threads (default: every core)")
      ->check(CLI::PositiveNumber);
  add_search_options(heatmap, heatmap_search, false);
  add_object_env_options(heatmap, heatmap_object_load, load, cache_dir, "object ", "environment ");

  // plinth validate
  std::vector<std::string> validate_objects, validate_envs;
  std::string validate_json;
  std::array<double, 3> validate_gravity = {0, 0, -1};
  double max_slope_deg = 30;
  int max_failures = 20;
  plinth::ValidationOptions validation;
  plinth::LoadOptions validate_object_load;
  auto* validate_cmd = app.add_subcommand(
      "validate",
      "Check the planner by physics: place each object at clicks sampled on each environment's "
      "upward surfaces, drop each answer in Bullet for 2 s (convex pieces by HACD, cached), "
      "and report the share that stays within 10 mm and 10 degrees");
  validate_cmd->add_option("--object", validate_objects, "Objects: model files or gen:NAME")
      ->required();
  validate_cmd->add_option("--env", validate_envs, "Environments: model files or gen:NAME")
      ->required();
  validate_cmd->add_option("--clicks", validation.clicks_per_env, "Clicks per environment")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  validate_cmd->add_option("--seed", validation.seed, "Seed of the click sampler")
      ->capture_default_str();
  validate_cmd
      ->add_option("--max-slope", max_slope_deg, "Clicks land on faces at most this steep, degrees")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str();
  validate_cmd->add_flag("--every-placement", validation.every_placement,
                         "Referee every feasible placement of each query (with --all), not only "
                         "the best");
  validate_cmd->add_flag("--all", validation.place.all,
                         "Test every candidate of each query (see plinth place --all)");
  validate_cmd->add_flag("--full-support", validation.place.full_support,
                         "Demand inclusion for convex-on-convex pairs too: no overhang");
  validate_cmd
      ->add_option("--gravity", validate_gravity,
                   "Direction of gravity X,Y,Z in the environments' frame")
      ->delimiter(',')
      ->capture_default_str();
  validate_cmd
      ->add_option("--concavity", validation.pieces.concavity,
                   "Deepest a referee piece's hull may stand off its surface, metres")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  double validate_tip_angle_deg = validation.place.min_tip_angle * 180 / M_PI;
  validate_cmd
      ->add_option("--min-tip-angle", validate_tip_angle_deg,
                   "Smallest tipping angle of a resting placement, degrees (see plinth place)")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str();
  validate_cmd->add_option("--json", validate_json, "Write every trial as JSON to this file");
  validate_cmd
      ->add_option("--failures", max_failures, "List at most this many placements that moved")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  add_object_env_options(validate_cmd, validate_object_load, load, cache_dir, "objects' ",
                         "environments' ");

  // plinth reach-map
  auto* reach_map_cmd = app.add_subcommand(
      "reach-map",
      "Build a robot arm's reachability map (hand positions x approach directions x rolls that "
      "some joint values reach), or inspect one; --check compares it with exact IK");
  plinth::ReachMapSource map_source{"", "base_link", "tool0", {}};
  std::string map_out, map_inspect, map_json;
  int map_check = 0;
  uint64_t map_seed = 1;
  auto* map_robot = reach_map_cmd->add_option("--robot", map_source.urdf, "The robot's URDF file");
  reach_map_cmd->add_option("--base-link", map_source.base_link, "The arm's base link")
      ->capture_default_str();
  reach_map_cmd->add_option("--tool-link", map_source.tool_link, "The arm's tool link")
      ->capture_default_str();
  reach_map_cmd->add_option("--voxel", map_source.options.voxel, "Edge of a position cell, metres")
      ->check(CLI::Range(1e-3, 10.0))
      ->capture_default_str();
  reach_map_cmd
      ->add_option("--directions", map_source.options.direction_cells,
                   "Approach-direction cells along each cube-face edge (6 N^2 directions)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  reach_map_cmd
      ->add_option("--rolls", map_source.options.rolls,
                   "Roll cells about the approach; 0: 1 when the last joint turns the tool freely, "
                   "else 8")
      ->check(CLI::Range(0, 360))
      ->capture_default_str();
  reach_map_cmd
      ->add_option("--missing", map_source.options.missing,
                   "Stop sampling when fewer than this share of a round's joint samples find a new "
                   "bin")
      ->check(CLI::Range(1e-7, 0.5))
      ->capture_default_str();
  auto* map_out_opt =
      reach_map_cmd->add_option("--out", map_out, "Write the map to this file")->needs(map_robot);
  auto* map_inspect_opt =
      reach_map_cmd->add_option("--inspect", map_inspect, "Read this map file instead of building")
          ->excludes(map_out_opt);
  reach_map_cmd
      ->add_option("--check", map_check,
                   "Ask the map and exact IK about N random hand poses (half from random joint "
                   "values, half uniform in the reach ball) and print how often they agree")
      ->check(CLI::Range(0, 10000000))
      ->needs(map_robot);
  reach_map_cmd->add_option("--seed", map_seed, "Seed of the --check poses")->capture_default_str();
  reach_map_cmd->add_option("--json", map_json, "Write what is printed as JSON to this file");
  reach_map_cmd->add_option("--cache", cache_dir,
                            "Keep built maps in this folder (default: $PLINTH_CACHE)");
  (void)map_inspect_opt;

  // plinth sweep
  auto* sweep_cmd = app.add_subcommand(
      "sweep",
      "Place every object at every click of every environment and keep the results in an SQLite "
      "store; rerun the same command to resume a sweep that was stopped. Under mpirun -n N the "
      "jobs split across the N ranks (each its own store DB.rank-K-of-N, merged into DB)");
  plinth::SweepSpec sweep;
  std::vector<std::string> sweep_objects, sweep_envs;
  std::string sweep_clicks = "random:16", sweep_db, sweep_spec;
  int sweep_threads = 0;
  sweep_cmd->add_option("SPEC", sweep_spec,
                        "A YAML sweep spec (see the README's Sweep specs); without one, "
                        "--objects and --envs say what to sweep");
  sweep_cmd->add_option("--objects", sweep_objects,
                        "Objects: model files, folders of them (searched recursively: a flat "
                        "folder or the PSB's db/N/mN/mN.off), globs or gen:NAME");
  sweep_cmd->add_option("--envs", sweep_envs,
                        "Environments: model files, folders as scenes of parts, globs or gen:NAME");
  sweep_cmd
      ->add_option("--clicks", sweep_clicks,
                   "grid:SPACING (a grid across gravity, a click on each upward surface under "
                   "each grid point), random:N[:SEED] (N on upward faces, area-weighted) or "
                   "X,Y,Z[;X,Y,Z...]")
      ->capture_default_str();
  sweep_cmd->add_option("--db", sweep_db,
                        "The SQLite result store (created, or resumed; default: the spec's "
                        "output.db)");
  sweep_cmd->add_option("--threads", sweep_threads, "Worker threads (default: every core)")
      ->check(CLI::Range(1, 1024));
  sweep_cmd
      ->add_option("--job-time-limit", sweep.place.time_limit_s,
                   "Stop a job that runs longer than this, seconds, and record it as timed out "
                   "(default: no limit)")
      ->check(CLI::PositiveNumber);
  sweep_cmd->add_option("--batch", sweep.batch, "Jobs per committed transaction")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  std::string sweep_shard;
  sweep_cmd->add_option("--shard", sweep_shard,
                        "Run shard K of N (K/N, 1-based): every job whose number leaves K-1 "
                        "divided by N, into its own store (plinth merge joins them)");
  sweep_cmd->add_option("--yaw-steps", sweep.place.yaw_steps, "Turns about the contact normal")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sweep_cmd->add_flag("--all", sweep.place.all,
                      "Test every candidate (the store keeps the best and the count)");
  sweep_cmd->add_flag("--no-clearance{false}", sweep.place.clearance,
                      "Skip the clearance distance (the costliest step of a job)");
  plinth::LoadOptions sweep_object_load, sweep_env_load;
  add_object_env_options(sweep_cmd, sweep_object_load, sweep_env_load, cache_dir, "objects' ",
                         "environments' ");
  double sweep_longest_side = 0;
  sweep_cmd
      ->add_option("--longest-side", sweep_longest_side,
                   "Scale each object to this longest side, metres (as --object-longest-side)")
      ->check(CLI::PositiveNumber);

  // plinth merge
  auto* merge_cmd =
      app.add_subcommand("merge", "Join the stores of a sweep's shards into one store");
  std::string merge_db;
  std::vector<std::string> merge_inputs;
  merge_cmd->add_option("--db", merge_db, "The joined store (created, or one of the same sweep)")
      ->required();
  merge_cmd->add_option("STORES", merge_inputs, "The shards' stores")->required();

  // plinth export
  auto* export_cmd =
      app.add_subcommand("export", "Write a sweep's result store as CSV or JSON Lines");
  std::string export_db, export_table = "jobs", export_out;
  bool export_csv = false, export_jsonl = false;
  export_cmd->add_option("DB", export_db, "The SQLite result store")->required();
  auto* csv_flag = export_cmd->add_flag("--csv", export_csv, "CSV with a header line");
  export_cmd->add_flag("--jsonl", export_jsonl, "JSON Lines: one object per row")
      ->excludes(csv_flag);
  export_cmd->add_option("--table", export_table, "jobs or models")
      ->check(CLI::IsMember({"jobs", "models"}))
      ->capture_default_str();
  export_cmd->add_option("--out", export_out, "Write to this file (default: standard output)");

  // plinth models
  auto* models = app.add_subcommand("models", "List the generated models and their parameters");

  // plinth report
  std::string report_db, report_out;
  plinth::ReportOptions report_options;
  auto* report_cmd = app.add_subcommand(
      "report",
      "Write a sweep's report: one HTML page with its pictures beside it (the models and their "
      "clustering beside the paper's Table I, where each object went on each environment, "
      "the clusters, the rejections, the stage timings, what failed)");
  report_cmd->add_option("DB", report_db, "The sweep's result store")->required();
  report_cmd->add_option("--out", report_out, "The report's folder (made if missing)")->required();
  report_cmd
      ->add_option("--max-heatmaps", report_options.max_heatmaps,
                   "Picture at most this many (object, environment) pairs; the rest are a table")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  report_cmd
      ->add_option("--max-renders", report_options.max_renders,
                   "Picture at most this many models with their clusters (environments first)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  report_cmd->add_option("--width", report_options.image_width, "Pictures' width in pixels")
      ->check(CLI::Range(200, 4000))
      ->capture_default_str();
  report_cmd->add_option("--cache", cache_dir,
                         "Folder caching clustered models (default $PLINTH_CACHE; none when "
                         "unset)");

  // plinth demo
  std::string demo_dir = (std::filesystem::temp_directory_path() / "plinth-demo").string();
  auto* demo = app.add_subcommand(
      "demo",
      "Load, repair and summarise generated and real models, place objects on analytic cases, "
      "then a small sweep with its report and a heatmap");
  demo->add_option("--out", demo_dir, "Folder of the sweep's store, report and heatmap")
      ->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // usage errors are bad input: exit 2 (help and version exit 0)
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (info->parsed()) {
      const plinth::Model model = plinth::load_model(model_path, load);
      const nlohmann::json j = plinth::model_json(model);
      if (json) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << plinth::model_text(model);
      }
      if (!json_file.empty()) {
        plinth::write_file_atomically(json_file, j.dump(2) + "\n");
      }
      return 0;
    }
    if (cluster->parsed()) {
      cluster_options.planar.max_angle = max_angle_deg * 3.14159265358979323846 / 180.0;
      const plinth::Model model = plinth::load_model(model_path, load);
      const plinth::ClusteredModel clusters =
          plinth::cluster_model(model.mesh, cluster_options, cache_dir);
      if (!cluster_json.empty()) {
        plinth::write_file_atomically(cluster_json,
                                      plinth::clusters_json(model, clusters).dump() + "\n");
      }
      if (!render_png.empty()) {
        plinth::RenderOptions ro;
        ro.width = render_size[0];
        ro.height = render_size[1];
        plinth::write_png(render_png,
                          plinth::render_clusters(model.mesh, clusters.face_cluster, ro));
      }
      std::cout << plinth::clusters_text(model, clusters);
      return 0;
    }
    if (place->parsed()) {
      place_options = search.options(cache_dir);
      if (!export_path.empty()) {
        plinth::check_export_format(export_path);
      }
      // both models loaded, clustered and prepared with the shared options; the object's own
      // scale
      plinth::LoadOptions o = load;
      o.scale = object_load.scale;
      o.longest_side = object_load.longest_side;
      const auto object = plinth::load_placement_model(object_path, o, cache_dir);
      const auto env = plinth::load_placement_model(env_path, load, cache_dir);
      const plinth::PlacementResult result = plinth::place(
          *object, *env, Eigen::Vector3d(click[0], click[1], click[2]), place_options);
      nlohmann::json j = plinth::placement_json(*object, *env, result);
      std::string verdicts;
      if (validate) {
        // the physics referee on every reported placement
        const std::vector<plinth::MatX3d> object_pieces =
            plinth::convex_pieces(object->model().mesh, {}, cache_dir);
        const std::vector<plinth::MatX3d> env_pieces =
            plinth::convex_pieces(env->model().mesh, {}, cache_dir);
        plinth::RefereeOptions referee;
        referee.drop.gravity_W = 9.81 * place_options.gravity_W.normalized();
        int stayed = 0, judged = 0;
        for (size_t k = 0; k < result.placements.size(); ++k) {
          const plinth::RefereeVerdict v = plinth::referee(
              object_pieces, object->model().centroid(), env_pieces, result.placements[k], referee);
          judged += v.judged ? 1 : 0;
          stayed += v.judged && v.stays ? 1 : 0;
          j["placements"][k]["physics"] =
              v.judged ? nlohmann::json{{"judged", true},
                                        {"stays", v.stays},
                                        {"moved", v.moved},
                                        {"turned_deg", v.turned * 180 / M_PI}}
                       : nlohmann::json{{"judged", false},
                                        {"why",
                                         "the object starts overlapping a convex piece of the "
                                         "environment by more than 2 mm"}};
        }
        j["physics_precision"] =
            judged > 0 ? nlohmann::json(double(stayed) / double(judged)) : nlohmann::json();
        const int unjudged = int(result.placements.size()) - judged;
        verdicts =
            "physics      " + std::to_string(stayed) + " of " + std::to_string(judged) +
            " judged placements stay in Bullet (2 s, 10 mm, 10 degrees)" +
            (unjudged > 0 ? "; " + std::to_string(unjudged) +
                                " not judged (starting inside a convex piece of the environment)"
                          : std::string()) +
            "\n";
      }
      if (!place_json.empty()) {
        plinth::write_file_atomically(place_json, j.dump(2) + "\n");
      }
      if (!export_path.empty()) {
        std::vector<Eigen::Isometry3d> poses;
        for (const plinth::Placement& p : result.placements) {
          poses.push_back(p.X_WO);
          if (!place_options.all) {
            break;
          }
        }
        plinth::export_scene(export_path, env->model().mesh, object->model().mesh, poses);
      }
      if (!place_render.empty()) {
        std::vector<Eigen::Isometry3d> poses;
        for (const plinth::Placement& p : result.placements) {
          poses.push_back(p.X_WO);
          if (!place_options.all) {
            break;
          }
        }
        plinth::write_png(place_render,
                          plinth::render_placement(env->model().mesh, object->model().mesh, poses));
      }
      std::cout << plinth::placement_text(*object, *env, result) << verdicts;
      return 0;
    }
    if (report_cmd->parsed()) {
      report_options.cache_dir = cache_dir;
      const plinth::ReportSummary r = plinth::write_report(report_db, report_out, report_options);
      std::printf("report       %s\n", r.index.c_str());
      std::printf("jobs         %lld of %lld in the store\n", static_cast<long long>(r.rows),
                  static_cast<long long>(r.jobs));
      std::printf("pictures     %d heatmaps, %d cluster renders\n", r.heatmaps, r.renders);
      for (const std::string& note : r.notes) {
        std::printf("note         %s\n", note.c_str());
      }
      return 0;
    }
    if (heatmap->parsed()) {
      plinth::HeatmapCommand command;
      command.object = heatmap_object;
      command.env = heatmap_env;
      command.object_load = load;
      command.object_load.scale = heatmap_object_load.scale;
      command.object_load.longest_side = heatmap_object_load.longest_side;
      command.env_load = load;
      command.options = heatmap_options;
      command.options.place = heatmap_search.options(cache_dir);
      command.options.level = heatmap_level;
      if (!heatmap_region.empty()) {
        command.options.region =
            Eigen::AlignedBox2d(Eigen::Vector2d(heatmap_region[0], heatmap_region[1]),
                                Eigen::Vector2d(heatmap_region[2], heatmap_region[3]));
        if (!(heatmap_region[0] < heatmap_region[2] && heatmap_region[1] < heatmap_region[3])) {
          throw std::invalid_argument("--region X0,Y0,X1,Y1 needs X0 < X1 and Y0 < Y1");
        }
      }
      command.options.value =
          heatmap_value == "yaws" ? plinth::HeatmapValue::kPoses : plinth::HeatmapValue::kMargin;
      command.options.cache_dir = cache_dir;
      command.options.db = heatmap_db;
      if (!heatmap_size.empty()) {
        command.image.width = heatmap_size[0];
        command.image.height = heatmap_size.size() > 1 ? heatmap_size[1] : 0;
      }
      command.png = heatmap_png;
      command.rejected_png = heatmap_rejected_png;
      command.json = heatmap_json_path;
      command.threads = heatmap_threads;
      return plinth::run_heatmap_command(command);
    }
    if (validate_cmd->parsed()) {
      validation.place.gravity_W =
          Eigen::Vector3d(validate_gravity[0], validate_gravity[1], validate_gravity[2]);
      if (!(validation.place.gravity_W.norm() > 0)) {
        throw std::invalid_argument("--gravity must not be zero");
      }
      validation.place.clearance = false;  // the referee does not use it
      validation.max_slope = max_slope_deg * M_PI / 180;
      validation.place.min_tip_angle = validate_tip_angle_deg * M_PI / 180;
      validation.cache_dir = cache_dir;
      // every model loaded and clustered once, then every query
      plinth::LoadOptions o = load;
      o.scale = validate_object_load.scale;
      o.longest_side = validate_object_load.longest_side;
      std::vector<std::unique_ptr<plinth::PlacementModel>> owned;
      std::vector<const plinth::PlacementModel*> objects, envs;
      for (const std::string& path : validate_objects) {
        owned.push_back(plinth::load_placement_model(path, o, cache_dir));
        objects.push_back(owned.back().get());
      }
      for (const std::string& path : validate_envs) {
        owned.push_back(plinth::load_placement_model(path, load, cache_dir));
        envs.push_back(owned.back().get());
      }
      const plinth::ValidationReport report = plinth::validate(objects, envs, validation);
      if (!validate_json.empty()) {
        plinth::write_file_atomically(
            validate_json, plinth::validation_json(objects, envs, report).dump(1) + "\n");
      }
      std::cout << plinth::validation_text(objects, envs, report, max_failures);
      return 0;
    }
    if (sweep_cmd->parsed() && !sweep_spec.empty()) {
      // a spec file: it says what to sweep; the command line only where, how fast and which part
      for (const CLI::Option* opt : sweep_cmd->get_options()) {
        const std::string name = opt->get_name();
        if (opt->count() > 0 &&
            !std::set<std::string>{"SPEC", "--db", "--threads", "--shard", "--cache", "--help"}
                 .count(name)) {
          throw std::invalid_argument(name + " and a spec file: give it in " + sweep_spec);
        }
      }
      plinth::SweepSpecFile file = plinth::read_sweep_spec(sweep_spec);
      if (sweep_cmd->count("--cache") > 0) {
        file.spec.cache_dir = cache_dir;
      }
      const std::string db = sweep_db.empty() ? file.db : sweep_db;
      if (db.empty()) {
        throw std::invalid_argument("plinth sweep needs --db FILE or output.db in " + sweep_spec);
      }
      file.spec.shard = sweep.shard;
      file.spec.shards = sweep.shards;
      if (!sweep_shard.empty()) {
        parse_shard(sweep_shard, file.spec);
      }
      return plinth::run_sweep_command(
          file.spec, db, sweep_threads > 0 ? sweep_threads : file.threads, {file.csv, file.jsonl});
    }
    if (sweep_cmd->parsed()) {
      if (sweep_objects.empty() || sweep_envs.empty() || sweep_db.empty()) {
        throw std::invalid_argument(
            "plinth sweep needs a SPEC file, or --objects, --envs and --db");
      }
      // the objects' load options: the shared ones, their own scale
      plinth::LoadOptions o = sweep_env_load;
      o.scale = sweep_object_load.scale;
      o.longest_side = sweep_longest_side > 0 ? sweep_longest_side : sweep_object_load.longest_side;
      sweep.objects = plinth::sweep_models(plinth::expand_model_paths(sweep_objects, false), o);
      sweep.envs =
          plinth::sweep_models(plinth::expand_model_paths(sweep_envs, true), sweep_env_load);
      sweep.clicks = plinth::parse_click_set(sweep_clicks);
      if (!sweep_shard.empty()) {
        parse_shard(sweep_shard, sweep);
      }
      sweep.cache_dir = cache_dir;
      return plinth::run_sweep_command(sweep, sweep_db, sweep_threads);
    }
    if (merge_cmd->parsed()) {
      const std::vector<std::filesystem::path> inputs(merge_inputs.begin(), merge_inputs.end());
      const plinth::MergeSummary m = plinth::merge_stores(merge_db, inputs);
      std::printf("merged       %zu stores into %s: %lld of %lld jobs%s\n", inputs.size(),
                  merge_db.c_str(), static_cast<long long>(m.rows), static_cast<long long>(m.jobs),
                  m.rows == m.jobs ? "" : " (rerun plinth sweep on it for the rest)");
      return 0;
    }
    if (export_cmd->parsed()) {
      if (!export_csv && !export_jsonl) {
        throw std::invalid_argument("export needs --csv or --jsonl");
      }
      std::ostringstream out;
      plinth::export_store(export_db, export_table, export_jsonl, out);
      if (export_out.empty()) {
        std::cout << out.str();
      } else {
        plinth::write_file_atomically(export_out, out.str());
      }
      return 0;
    }
    if (reach_map_cmd->parsed()) {
      return run_reach_map(map_source, map_inspect, map_out, cache_dir, map_check, map_seed,
                           map_json);
    }
    if (models->parsed()) {
      for (const auto& g : plinth::gen::generators()) {
        std::cout << "gen:" << g.name << "\n    " << g.description << "\n   ";
        for (const auto& [key, value] : g.defaults) {
          std::cout << " " << key << "=" << value;
        }
        std::cout << "\n";
      }
      return 0;
    }
    if (demo->parsed()) {
      return plinth::run_demo(plinth::shared_datasets(), demo_dir, std::cout);
    }
  } catch (const plinth::InputError& e) {
    std::cerr << "plinth: error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "plinth: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "plinth: internal error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "plinth: internal error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
