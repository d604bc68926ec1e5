// SPDX-License-Identifier: GPL-3.0-or-later
// The plinth binary as a user meets it: exit codes, messages naming the file, JSON output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <string>

#include "engine/datasets_path.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

using ::testing::HasSubstr;

struct CliRun {
  int code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// run `plinth ARGS` (after `prefix`, a command such as `timeout 1` that runs it), capturing
// both streams and the exit code
CliRun plinth(const std::string& args, const std::string& prefix = "") {
  const std::string err_file = (test::temp_dir() / "stderr.txt").string();
  const std::string cmd = prefix + std::string(PLINTH_BINARY) + " " + args + " 2>" + err_file;
  CliRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  for (size_t n; (n = fread(buf.data(), 1, buf.size(), pipe)) > 0;) {
    r.out.append(buf.data(), n);
  }
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

// every row of a table of the store `db` (plinth export --jsonl), times aside
std::vector<nlohmann::json> store_rows(const std::string& db, const std::string& table = "jobs") {
  const CliRun r = plinth("export " + db + " --jsonl --table " + table);
  EXPECT_EQ(r.code, 0) << r.err;
  std::vector<nlohmann::json> out;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    for (const char* time : {"time_s", "load_s", "cluster_s"}) {
      j.erase(time);
    }
    out.push_back(j);
  }
  return out;
}

TEST(Cli, MalformedFilesExitTwoNamingTheFile) {
  const std::string dir = std::string(PLINTH_TEST_DATA) + "/bad/";
  std::ifstream manifest(dir + "expected.tsv");
  ASSERT_TRUE(manifest) << "missing " << dir << "expected.tsv";
  int cases = 0;
  std::set<std::string> files;
  for (std::string line; std::getline(manifest, line);) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    std::istringstream fields(line);
    std::string file, message, args;
    std::getline(fields, file, '\t');
    std::getline(fields, message, '\t');
    std::getline(fields, args);
    const CliRun r = plinth("info '" + dir + file + "' " + args);
    SCOPED_TRACE(file + " " + args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr(dir + file));
    EXPECT_THAT(r.err, HasSubstr(message));
    EXPECT_TRUE(r.out.empty()) << "no half-written output: " << r.out;
    ++cases;
    files.insert(file);
  }
  // and every file of the folder is a case: at least 30 faults, each in a file of its own
  EXPECT_GE(files.size(), 30u);
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "expected.tsv" || files.count(name)) << name << " has no case";
  }
  EXPECT_GE(cases, 31);
}

TEST(Cli, InfoJsonDescribesTheModel) {
  const CliRun r = plinth("info gen:cube:side=0.2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["triangles"], 12);
  EXPECT_EQ(j["closed"], true);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_NEAR(j["volume"].get<double>(), 0.008, 1e-12);
  EXPECT_NEAR(j["area"].get<double>(), 0.24, 1e-12);
  EXPECT_EQ(j["centroid_kind"], "volume");
  EXPECT_EQ(j["repairs"]["flipped_faces"], 0);
}

TEST(Cli, InfoTextAndJsonFile) {
  const std::string json_path = (test::temp_dir() / "mug.json").string();
  const CliRun r = plinth("info gen:mug --json-file " + json_path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("closed       yes, genus 1"));
  std::ifstream f(json_path);
  EXPECT_EQ(nlohmann::json::parse(f)["genus"], 1);
}

TEST(Cli, OpenModelHasNoVolume) {
  const std::string path =
      test::write_file("sheet.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const CliRun r = plinth("info " + path + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["closed"], false);
  EXPECT_TRUE(j["volume"].is_null());
  EXPECT_EQ(j["border_edges"], 3);
  EXPECT_EQ(j["centroid_kind"], "surface");
}

TEST(Cli, UsageErrorsExitTwoAndHelpExitsZero) {
  EXPECT_EQ(plinth("--help").code, 0);
  EXPECT_EQ(plinth("info --help").code, 0);
  EXPECT_EQ(plinth("").code, 2);
  EXPECT_EQ(plinth("info").code, 2);
  EXPECT_EQ(plinth("info gen:cube --no-such-flag").code, 2);
  EXPECT_EQ(plinth("info gen:cube --scale -1").code, 2);
  EXPECT_EQ(plinth("info gen:cube --scale 2 --longest-side 1").code, 2);
  const CliRun unknown = plinth("info gen:sphere");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("gen:sphere: unknown generated model"));
}

TEST(Cli, ClusterJsonInTheDocumentedFormat) {
  // a cube whose seventh file face repeats a vertex: repair drops it, face_cluster says -1
  const std::string off =
      "OFF\n8 7 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
      "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n3 0 0 1\n4 3 0 4 7\n";
  const std::string model = test::write_file("cube.off", off);
  const std::string json_path = (test::temp_dir() / "clusters.json").string();
  const CliRun r = plinth("cluster " + model + " --json " + json_path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("6 convex"));
  std::ifstream f(json_path);
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["model"], model);
  EXPECT_EQ(j["triangles"], 12);
  EXPECT_GE(j["time_s"].get<double>(), 0.0);
  ASSERT_EQ(j["clusters"].size(), 6u);
  for (const auto& k : j["clusters"]) {
    for (const char* key : {"id", "area", "normal", "cog", "convexity", "table_leg", "parts",
                            "triangles", "neighbors", "holes"}) {
      EXPECT_TRUE(k.contains(key)) << key;
    }
    EXPECT_EQ(k["convexity"], "CONVEX");
    EXPECT_EQ(k["triangles"], 2);
    EXPECT_EQ(k["neighbors"].size(), 4u);
  }
  const auto fc = j["face_cluster"].get<std::vector<int>>();
  ASSERT_EQ(fc.size(), 7u);
  EXPECT_EQ(fc[5], -1);
  // the two opposite faces (bottom, top) are different clusters
  EXPECT_NE(fc[0], fc[1]);
}

TEST(Cli, ClusterRenderWritesAPngOfTheAskedSize) {
  const std::string png = (test::temp_dir() / "mug.png").string();
  const CliRun r = plinth("cluster gen:mug --render " + png + " --size 160 120");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream f(png, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), {});
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  // width and height, big-endian, in the IHDR chunk
  auto be32 = [&](size_t at) {
    return (uint8_t(bytes[at]) << 24) | (uint8_t(bytes[at + 1]) << 16) |
           (uint8_t(bytes[at + 2]) << 8) | uint8_t(bytes[at + 3]);
  };
  EXPECT_EQ(be32(16), 160u);
  EXPECT_EQ(be32(20), 120u);
  EXPECT_EQ(plinth("cluster gen:mug --render /no/such/dir/x.png").code, 2);
}

TEST(Cli, ClusterOptionsAndBadInput) {
  EXPECT_EQ(plinth("cluster gen:cylinder --thickness 0.0001 --max-angle 5").code, 0);
  EXPECT_EQ(plinth("cluster gen:cylinder --max-angle 200").code, 2);
  const CliRun bad = plinth("cluster " + std::string(PLINTH_TEST_DATA) + "/bad/empty.off");
  EXPECT_EQ(bad.code, 2);
  EXPECT_THAT(bad.err, HasSubstr("empty file"));
}

TEST(Cli, PlaceJsonInTheDocumentedFormatAndAnExport) {
  const std::string json = (test::temp_dir() / "place.json").string();
  const std::string glb = (test::temp_dir() / "place.glb").string();
  const CliRun r = plinth(
      "place --object gen:cube --env gen:table --click 0.1,0.05,0.75 --all "
      "--yaw-steps 2 --json " +
      json + " --export " + glb + " --render " + json + ".png");
  ASSERT_EQ(r.code, 0) << r.err;
  // the picture: of the default size
  const cv::Mat picture = cv::imread(json + ".png", cv::IMREAD_COLOR);
  ASSERT_FALSE(picture.empty());
  EXPECT_EQ(picture.cols, 800);
  EXPECT_EQ(picture.rows, 600);
  EXPECT_THAT(r.out, HasSubstr("placements   24"));
  std::ifstream f(json);
  const nlohmann::json j = nlohmann::json::parse(f);
  // 6 faces x 2 yaws x 2 targets, each with its pose, clusters and scores
  ASSERT_EQ(j["placements"].size(), 24u);
  EXPECT_EQ(j["candidates"], 24);
  const nlohmann::json& best = j["placements"][0];
  for (const char* key : {"position", "quaternion", "object_cluster", "env_cluster", "kind",
                          "margin", "clearance", "click_distance"}) {
    EXPECT_TRUE(best.contains(key)) << key;
  }
  EXPECT_EQ(best["kind"], "rest");
  EXPECT_EQ(best["quaternion"].size(), 4u);
  EXPECT_NEAR(best["click_distance"].get<double>(), 0.0, 1e-9);
  for (const char* test : {"convexity", "inclusion", "stability", "collision"}) {
    EXPECT_EQ(j["rejected"][test], 0) << test;
  }
  EXPECT_TRUE(j["time_s"].is_number());
  // the export: a GLB with the table and 24 cubes
  const CliRun info = plinth("info " + glb + " --json");
  ASSERT_EQ(info.code, 0) << info.err;
  const CliRun table = plinth("info gen:table --json");
  EXPECT_EQ(nlohmann::json::parse(info.out)["triangles"],
            12 * 24 + nlohmann::json::parse(table.out)["triangles"].get<int>());
}

TEST(Cli, PlaceBadInputExitsTwoAndSaysWhy) {
  // a click off the environment names it
  CliRun r = plinth("place --object gen:cube --env gen:table --click 5,5,5");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("gen:table: the click (5, 5, 5) is farther than 0.02 m"));
  // a contact point off the object names it
  r = plinth("place --object gen:cube --env gen:table --click 0,0,0.75 --contact 1,1,1");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("gen:cube: the contact point (1, 1, 1)"));
  // points that are not triples, no gravity, a missing object file
  r = plinth("place --object gen:cube --env gen:table --click 0,0,0.75 --contact 1,1");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--contact takes points X,Y,Z"));
  r = plinth("place --object gen:cube --env gen:table --click 0,0,0.75 --gravity 0,0,0");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("gravity"));
  r = plinth("place --object /no/such.off --env gen:table --click 0,0,0.75");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("/no/such.off: no such file"));
  // an unknown export format fails before anything is written
  const std::string out = (test::temp_dir() / "scene.obj").string();
  r = plinth("place --object gen:cube --env gen:table --click 0,0,0.75 --export " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("use .glb or .ply"));
  // no placement is not an error: exit 0 and the reason
  r = plinth("place --object gen:box:x=0.2,y=0.1,z=0.08 --env gen:wall_ledge --click 0,-0.025,0.3");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("placements   none: no candidate passed"));
}

TEST(Cli, PlaceValidateDropsEachPlacementInBullet) {
  const std::string json = (test::temp_dir() / "validate.json").string();
  const CliRun r = plinth(
      "place --object gen:l_shape --env gen:box:x=1,y=1,z=0.05 "
      "--click 0.1,0,0.05 --all --validate --no-clearance --json " +
      json);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("judged placements stay in Bullet"));
  std::ifstream f(json);
  const nlohmann::json j = nlohmann::json::parse(f);
  ASSERT_FALSE(j["placements"].empty());
  for (const nlohmann::json& p : j["placements"]) {
    EXPECT_TRUE(p["physics"]["judged"].get<bool>());
    EXPECT_TRUE(p["physics"]["stays"].get<bool>());
    EXPECT_LT(p["physics"]["moved"].get<double>(), 0.01);
  }
  EXPECT_EQ(j["physics_precision"], 1.0);
}

TEST(Cli, ValidateSweepsObjectsOverEnvironmentsAndWritesEveryTrial) {
  const std::string json = (test::temp_dir() / "sweep.json").string();
  const CliRun r = plinth(
      "validate --object gen:cube gen:l_shape --env gen:table gen:box:x=1,y=1,z=0.05 "
      "--clicks 3 --seed 5 --json " +
      json);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("2 objects x 2 environments: 12 queries"));
  EXPECT_THAT(r.out, HasSubstr("judged placements stay (100.00%)"));
  std::ifstream f(json);
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["queries"], 12);
  EXPECT_EQ(j["objects"].size(), 2u);
  EXPECT_EQ(j["precision"], 1.0);
  ASSERT_FALSE(j["trials"].empty());
  EXPECT_EQ(j["trials"][0]["placement"]["position"].size(), 3u);
  EXPECT_TRUE(j["trials"][0]["physics"]["stays"].get<bool>());
}

TEST(Cli, ValidateBadInputExitsTwoNamingIt) {
  const CliRun missing = plinth("validate --object no/such/mug.ply --env gen:table");
  EXPECT_EQ(missing.code, 2);
  EXPECT_THAT(missing.err, HasSubstr("no/such/mug.ply"));
  const CliRun gravity = plinth("validate --object gen:cube --env gen:table --gravity 0,0,0");
  EXPECT_EQ(gravity.code, 2);
  EXPECT_THAT(gravity.err, HasSubstr("--gravity"));
  EXPECT_EQ(plinth("validate --object gen:cube").code, 2);  // no --env
}

TEST(Cli, PlaceWithARobotKeepsWhatItsArmReaches) {
  const std::string urdf = std::string(PLINTH_ROBOTS) + "/ur5.urdf";
  const std::string json = (test::temp_dir() / "reach.json").string();
  const CliRun near = plinth(
      "place --object gen:cube --env gen:table:x=3,y=1 --click -0.8,0.1,0.75 "
      "--robot " +
      urdf + " --base -1.3,0,0.75,90 --json " + json);
  ASSERT_EQ(near.code, 0) << near.err;
  std::ifstream f(json);
  const nlohmann::json j = nlohmann::json::parse(f);
  ASSERT_FALSE(j["placements"].empty());
  EXPECT_EQ(j["placements"][0]["reach"], true);
  EXPECT_EQ(j["placements"][0]["joints"].size(), 6u);
  EXPECT_EQ(j["rejected"]["reach"], 0);
  const CliRun far = plinth(
      "place --object gen:cube --env gen:table:x=3,y=1 --click 1.2,0.1,0.75 "
      "--robot " +
      urdf + " --base -1.3,0,0.75");
  ASSERT_EQ(far.code, 0) << far.err;
  EXPECT_THAT(far.out, HasSubstr("48 rejected by reach"));
  const CliRun missing = plinth(
      "place --object gen:cube --env gen:table --click 0,0,0.75 "
      "--robot no/arm.urdf");
  EXPECT_EQ(missing.code, 2);
  EXPECT_THAT(missing.err, HasSubstr("no/arm.urdf"));
  const CliRun bad_grasp = plinth(
      "place --object gen:cube --env gen:table --click 0,0,0.75 "
      "--robot " +
      urdf + " --grasp 1,2,3");
  EXPECT_EQ(bad_grasp.code, 2);
  EXPECT_THAT(bad_grasp.err, HasSubstr("--grasp takes"));
}

TEST(Cli, ReachMapBuildsInspectsChecksAndAnswersPlace) {
  const std::string urdf = std::string(PLINTH_ROBOTS) + "/ur5.urdf";
  const std::string map = (test::temp_dir() / "ur5.prm").string();
  const std::string json = (test::temp_dir() / "map.json").string();
  // built coarse, written, checked against exact IK
  const CliRun built = plinth("reach-map --robot " + urdf + " --voxel 0.1 --directions 2 --out " +
                              map + " --check 200 --json " + json);
  ASSERT_EQ(built.code, 0) << built.err;
  EXPECT_THAT(built.out, HasSubstr("24 approach directions"));
  EXPECT_THAT(built.out, HasSubstr("200 hand poses"));
  std::ifstream f(json);
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["voxel"], 0.1);
  EXPECT_EQ(j["check"]["poses"], 200);
  EXPECT_GT(j["check"]["agree"].get<int>(), 180);
  // inspected: the same map
  const CliRun inspected = plinth("reach-map --inspect " + map);
  ASSERT_EQ(inspected.code, 0) << inspected.err;
  EXPECT_THAT(inspected.out, HasSubstr("read from " + map));
  EXPECT_THAT(inspected.out, HasSubstr(std::to_string(j["reached"].get<uint64_t>()) + " reached"));
  // place answers from it: the map rejects the far end, IK confirms the near one
  const std::string place_json = (test::temp_dir() / "place.json").string();
  const CliRun near =
      plinth("place --object gen:cube --env gen:table:x=3,y=1 --click -0.8,0.1,0.75 --robot " +
             urdf + " --base -1.3,0,0.75 --reach-map " + map + " --json " + place_json);
  ASSERT_EQ(near.code, 0) << near.err;
  std::ifstream g(place_json);
  const nlohmann::json p = nlohmann::json::parse(g);
  ASSERT_FALSE(p["placements"].empty());
  EXPECT_EQ(p["placements"][0]["reach_by"], "map, confirmed by ik");
  EXPECT_EQ(p["reach_answers"]["ik_confirmed"], 1);
  const CliRun far =
      plinth("place --object gen:cube --env gen:table:x=3,y=1 --click 1.2,0.1,0.75 --robot " +
             urdf + " --base -1.3,0,0.75 --reach-map " + map);
  ASSERT_EQ(far.code, 0) << far.err;
  EXPECT_THAT(far.out, HasSubstr("48 rejected by the map, 0 by exact IK"));
  // another arm's map, a damaged one, and no robot: errors naming the file or the option
  const CliRun other = plinth("place --object gen:cube --env gen:table --click 0,0,0.75 --robot " +
                              urdf + " --tool-link link_6 --reach-map " + map);
  EXPECT_EQ(other.code, 2);
  EXPECT_THAT(other.err, HasSubstr("built for another URDF"));
  {
    std::ofstream damage(map, std::ios::binary | std::ios::in | std::ios::out);
    damage.seekp(200);
    damage.put('\x7f');
  }
  const CliRun damaged = plinth("reach-map --inspect " + map);
  EXPECT_EQ(damaged.code, 2);
  EXPECT_THAT(damaged.err, HasSubstr(map + ": "));
  const CliRun nothing = plinth("reach-map");
  EXPECT_EQ(nothing.code, 2);
  EXPECT_THAT(nothing.err, HasSubstr("--robot URDF"));
}

// the sweep the interruption tests stop and resume (a few seconds), its store's path to follow
constexpr char kInterruptedSweep[] =
    "sweep --objects gen:cube gen:mug gen:box --envs gen:table gen:shelf --clicks grid:0.04 "
    "--no-clearance --batch 4 --threads 2 --db ";

// run kInterruptedSweep uninterrupted into `db`; returns its wall time, seconds
double uninterrupted_sweep(const std::string& db) {
  const auto t0 = std::chrono::steady_clock::now();
  const CliRun r = plinth(kInterruptedSweep + db);
  EXPECT_EQ(r.code, 0) << r.err;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// SIGTERM (a scheduler's time limit) stops a sweep cleanly: what finished is committed, the exit
// is 143 with a message saying so, and a rerun completes it as an uninterrupted run
TEST(Cli, SweepStoppedBySigtermCommitsWhatRanAndResumes) {
  const std::string args = kInterruptedSweep;
  const std::string whole = (test::temp_dir() / "whole.db").string();
  const double duration = uninterrupted_sweep(whole);
  const std::string stopped = (test::temp_dir() / "stopped.db").string();
  char limit[32];
  std::snprintf(limit, sizeof limit, "%.2f", 0.6 * duration);
  const CliRun r =
      plinth(args + stopped, "timeout --preserve-status -s TERM " + std::string(limit) + " ");
  if (r.code != 0) {
    ASSERT_EQ(r.code, 143) << r.err;
    EXPECT_THAT(r.err, HasSubstr("stopped by a signal"));
    EXPECT_THAT(r.err, HasSubstr("rerun the same command to resume"));
    // every job it says it ran is in the store, and no more
    const auto rows = store_rows(stopped);
    EXPECT_THAT(r.err, HasSubstr(std::to_string(rows.size()) + " jobs of this run committed"));
    EXPECT_LT(rows.size(), store_rows(whole).size());
  }
  const CliRun resumed = plinth(args + stopped);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(store_rows(stopped), store_rows(whole));
}

// a sweep killed with SIGKILL at pseudo-random moments, rerun each time, ends with the store
// of an uninterrupted run: every job once, nothing lost
TEST(Cli, SweepKilledAndResumedEqualsAnUninterruptedRun) {
  const std::string args = kInterruptedSweep;
  const std::string whole = (test::temp_dir() / "whole.db").string();
  const double duration = uninterrupted_sweep(whole);
  const std::string killed = (test::temp_dir() / "killed.db").string();
  uint64_t state = 12345;
  int kills = 0, code = -1;
  for (int run = 0; run < 12 && code != 0; ++run) {
    // kill after 10% to 60% of an uninterrupted run's time (which includes loading the models)
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double after = duration * (0.1 + 0.5 * double(state >> 40) / double(1ull << 24));
    char limit[32];
    std::snprintf(limit, sizeof limit, "%.2f", after);
    const CliRun r = plinth(args + killed, "timeout -s KILL " + std::string(limit) + " ");
    code = r.code;
    kills += code == 137 ? 1 : 0;  // timeout's exit for a KILLed child
    ASSERT_TRUE(code == 0 || code == 137) << "exit " << code;
  }
  EXPECT_GE(kills, 2);
  const CliRun finished = plinth(args + killed);
  ASSERT_EQ(finished.code, 0) << finished.err;
  // the same rows, times aside

  const auto a = store_rows(whole), b = store_rows(killed);
  EXPECT_GT(a.size(), 100u);
  EXPECT_EQ(a, b);
  // CSV export: a header and a line per job
  const CliRun csv = plinth("export " + killed + " --csv");
  EXPECT_EQ(size_t(std::count(csv.out.begin(), csv.out.end(), '\n')), a.size() + 1);
  EXPECT_THAT(csv.out, HasSubstr("id,object,env,click,"));
  // bad input: not a store, no format
  const CliRun missing = plinth("export " + (test::temp_dir() / "none.db").string() + " --csv");
  EXPECT_EQ(missing.code, 2);
  EXPECT_THAT(missing.err, HasSubstr("none.db"));
  EXPECT_EQ(plinth("export " + killed).code, 2);
  // shards joined by plinth merge: the same store
  std::string parts;
  for (const char* shard : {"1/2", "2/2"}) {
    const std::string db =
        (test::temp_dir() / ("part" + std::string(1, shard[0]) + ".db")).string();
    const CliRun r = plinth(args + db + " --shard " + shard);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr(std::string("shard ") + shard));
    parts += " " + db;
  }
  const std::string joined = (test::temp_dir() / "joined.db").string();
  const CliRun merged = plinth("merge --db " + joined + parts);
  ASSERT_EQ(merged.code, 0) << merged.err;
  EXPECT_EQ(store_rows(joined), a);
  EXPECT_EQ(plinth(args + joined + " --shard 3/2").code, 2);
  EXPECT_EQ(plinth("sweep --objects gen:cube --envs gen:table --clicks grid:x --db " + killed).code,
            2);
}

// a file size limit the store outgrows, as a full disk (ulimit -f, in the 512-byte blocks of
// sh; its signal ignored, for a full disk sends none): a sweep's writes fail part-way through
constexpr char kStoreLimit[] = "trap '' XFSZ; ulimit -f 400; ";

// every row of `part` is the row of its id in `whole`
void expect_rows_of(const std::vector<nlohmann::json>& part,
                    const std::vector<nlohmann::json>& whole) {
  for (const nlohmann::json& row : part) {
    const size_t id = row.at("id").get<size_t>();
    ASSERT_LT(id, whole.size());
    EXPECT_EQ(row, whole[id]);
  }
}

// a full disk stops a sweep with an error naming the store; what it committed is kept, and a
// rerun once there is room completes it as an uninterrupted run
TEST(Cli, SweepOnAFullDiskKeepsWhatItCommittedAndResumes) {
  const std::string whole = (test::temp_dir() / "whole.db").string();
  uninterrupted_sweep(whole);
  const auto all = store_rows(whole);
  const std::string full = (test::temp_dir() / "full.db").string();
  const CliRun r = plinth(kInterruptedSweep + full, kStoreLimit);
  ASSERT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(full + ": result store: "));
  EXPECT_THAT(r.err, HasSubstr("the jobs committed before it are kept"));
  const auto kept = store_rows(full);
  EXPECT_GT(kept.size(), 0u);
  EXPECT_LT(kept.size(), all.size());
  expect_rows_of(kept, all);
  const CliRun resumed = plinth(kInterruptedSweep + full);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(store_rows(full), all);
}

// a store that cannot be written (a read-only folder and file) is an error naming it, and it is
// left as it was; once writable, a rerun completes it
TEST(Cli, SweepIntoAReadOnlyStoreSaysSoAndChangesNothing) {
  const std::string whole = (test::temp_dir() / "whole.db").string();
  uninterrupted_sweep(whole);
  const std::filesystem::path dir = test::temp_dir() / "readonly";
  std::filesystem::create_directories(dir);
  const std::string db = (dir / "part.db").string();
  ASSERT_EQ(plinth(kInterruptedSweep + db, kStoreLimit).code, 2);
  const auto before = store_rows(db);
  ASSERT_FALSE(before.empty());
  // read-only: by modes, and for root (whom modes do not stop) as another user
  using std::filesystem::perms;
  std::filesystem::permissions(db, perms::owner_read | perms::group_read | perms::others_read);
  std::filesystem::permissions(dir, perms::owner_read | perms::owner_exec | perms::group_read |
                                        perms::group_exec | perms::others_read |
                                        perms::others_exec);
  const std::string as =
      ::getuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  const CliRun r = plinth(kInterruptedSweep + db, as);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(db + ": "));
  EXPECT_THAT(r.err, HasSubstr("result store"));
  std::filesystem::permissions(dir, perms::owner_all, std::filesystem::perm_options::add);
  std::filesystem::permissions(db, perms::owner_write, std::filesystem::perm_options::add);
  EXPECT_EQ(store_rows(db), before);
  const CliRun resumed = plinth(kInterruptedSweep + db);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(store_rows(db), store_rows(whole));
}

// an OFF box x by y by z standing on the origin
std::string box_off(double x, double y, double z) {
  std::ostringstream s;
  s << "OFF\n8 6 0\n";
  for (int k = 0; k < 8; ++k) {
    s << ((k & 1) ? x / 2 : -x / 2) << ' ' << ((k & 2) ? y / 2 : -y / 2) << ' '
      << ((k & 4) ? z : 0.0) << '\n';
  }
  s << "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
  return s.str();
}

// a model file deleted since a sweep's jobs ran: the rerun keeps every committed row, fails the
// object's pending jobs with its error and completes the rest; a changed object, or a deleted
// environment (its clicks number the jobs), is an error naming the store and the model
TEST(Cli, SweepResumesPastADeletedObjectAndRefusesAChangedOne) {
  const std::filesystem::path dir = test::temp_dir();
  const std::string a = test::write_file("a.off", box_off(0.1, 0.1, 0.1));
  const std::string b = test::write_file("b.off", box_off(0.2, 0.1, 0.05));
  const std::string c = test::write_file("c.off", box_off(0.05, 0.05, 0.2));
  const std::string slab = test::write_file("slab.off", box_off(1.0, 0.8, 0.05));
  const std::string args = "sweep --objects " + a + " " + b + " " + c + " --envs gen:table " +
                           slab + " --clicks grid:0.1 --no-clearance --batch 4 --threads 2 --db ";
  const std::string whole = (dir / "whole.db").string(), part = (dir / "part.db").string();
  ASSERT_EQ(plinth(args + whole).code, 0);
  const auto all = store_rows(whole);
  ASSERT_EQ(plinth(args + part, kStoreLimit).code, 2);
  const auto before = store_rows(part);
  ASSERT_FALSE(before.empty());
  ASSERT_LT(before.size(), all.size());

  // b deleted: the sweep completes, b's pending jobs with its error
  std::filesystem::rename(b, dir / "b.saved");
  const CliRun resumed = plinth(args + part);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  const auto after = store_rows(part);
  ASSERT_EQ(after.size(), all.size());
  expect_rows_of(before, after);
  std::set<int64_t> committed;
  for (const auto& row : before) {
    committed.insert(row.at("id").get<int64_t>());
  }
  int failed = 0;
  for (const auto& row : after) {
    if (committed.count(row.at("id").get<int64_t>())) {
      continue;
    }
    if (row.at("object").get<int>() == 1) {
      EXPECT_THAT(row.at("error").get<std::string>(), HasSubstr("b.off")) << row;
      ++failed;
    } else {
      EXPECT_EQ(row, all[row.at("id").get<size_t>()]);
    }
  }
  EXPECT_GT(failed, 0);
  // its model row keeps what was measured, with why it did not load
  for (const auto& m : store_rows(part, "models")) {
    if (m.at("role") == "object" && m.at("id") == 1) {
      EXPECT_GT(m.at("triangles").get<int64_t>(), 0);
      EXPECT_THAT(m.at("error").get<std::string>(), HasSubstr("b.off"));
    }
  }

  // b back but changed: another sweep's object
  test::write_file("b.off", box_off(0.3, 0.1, 0.05));
  const CliRun changed = plinth(args + part);
  EXPECT_EQ(changed.code, 2);
  EXPECT_THAT(changed.err, HasSubstr(part + ": object 1 (" + b + ") has changed"));
  // b as it was: nothing left to run
  std::filesystem::rename(dir / "b.saved", b);
  const CliRun again = plinth(args + part);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(store_rows(part), after);

  // the environment deleted: its clicks number the jobs, so no resume without it
  const std::string part2 = (dir / "part2.db").string();
  ASSERT_EQ(plinth(args + part2, kStoreLimit).code, 2);
  std::filesystem::remove(slab);
  const CliRun no_env = plinth(args + part2);
  EXPECT_EQ(no_env.code, 2);
  EXPECT_THAT(no_env.err, HasSubstr(part2 + ": environment 1 (" + slab + ") loaded when"));
  EXPECT_THAT(no_env.err, HasSubstr("its clicks number the jobs"));
}

// a sweep from a spec file: its outputs, its composed scene and region, and the same store as
// the same sweep given by options
TEST(Cli, SweepFromASpecFile) {
  const std::string spec = test::write_file("sweep.yaml", R"(
objects: [gen:cube, gen:mug]
environments:
  - gen:table
  - name: two tables
    scene:
      - {path: gen:table}
      - {path: gen:table, pose: [2, 0, 0, 90]}
clicks: grid:0.2
placement: {clearance: false}
output: {db: out.db, jsonl: out.jsonl, csv: out.csv}
)");
  const CliRun run = plinth("sweep " + spec);
  ASSERT_EQ(run.code, 0) << run.err;
  const std::filesystem::path dir = test::temp_dir();
  EXPECT_TRUE(std::filesystem::exists(dir / "out.db"));
  EXPECT_THAT(run.out, HasSubstr("exported     " + (dir / "out.jsonl").string()));
  // one JSON line per job; the two-table scene has clicks on both tables
  std::ifstream jsonl(dir / "out.jsonl");
  std::map<int, int> jobs_per_env;
  int lines = 0, on_first = 0, on_second = 0;
  for (std::string line; std::getline(jsonl, line); ++lines) {
    const nlohmann::json j = nlohmann::json::parse(line);
    ++jobs_per_env[j["env"].get<int>()];
    if (j["env"] == 1) {
      const double x = j["click_x"].get<double>();
      on_first += x < 0.8 ? 1 : 0;
      on_second += x > 1.2 ? 1 : 0;
    }
  }
  ASSERT_EQ(jobs_per_env.size(), 2u);
  EXPECT_GT(jobs_per_env[0], 10);
  EXPECT_GT(on_first, jobs_per_env[0] / 2);
  EXPECT_GT(on_second, jobs_per_env[0] / 2);
  EXPECT_EQ(on_first + on_second, jobs_per_env[1]);
  std::ifstream csv(dir / "out.csv");
  int csv_lines = 0;
  for (std::string line; std::getline(csv, line);) {
    ++csv_lines;
  }
  EXPECT_EQ(csv_lines, lines + 1);
  // the same sweep by options, on the spec's store: nothing left to run
  const CliRun flags = plinth(
      "sweep --objects gen:cube gen:mug --envs gen:table --clicks grid:0.2 --no-clearance --db " +
      (dir / "one.db").string());
  ASSERT_EQ(flags.code, 0) << flags.err;
  const std::string one_table = test::write_file("one.yaml", R"(
objects: [gen:cube, gen:mug]
environments: [gen:table]
clicks: grid:0.2
placement: {clearance: false}
)");
  const CliRun resumed = plinth("sweep " + one_table + " --db " + (dir / "one.db").string());
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_THAT(resumed.out, HasSubstr("ran          0 (" + std::to_string(jobs_per_env[0])));
  // a region: only the clicks inside it
  const std::string region = test::write_file("region.yaml", R"(
objects: [gen:cube]
environments: [gen:table]
clicks: {grid: 0.2, region: {min: [0, -1, 0], max: [1, 1, 2]}}
placement: {clearance: false}
output: {db: region.db, jsonl: region.jsonl}
)");
  ASSERT_EQ(plinth("sweep " + region).code, 0);
  std::ifstream in_region(dir / "region.jsonl");
  int region_jobs = 0;
  for (std::string line; std::getline(in_region, line); ++region_jobs) {
    EXPECT_GE(nlohmann::json::parse(line)["click_x"].get<double>(), 0);
  }
  EXPECT_GT(region_jobs, 2);
  EXPECT_LT(region_jobs, jobs_per_env[0] / 2 + 3);
  // errors: a bad key, options beside a spec, no store
  const std::string bad =
      test::write_file("bad.yaml", "objects: [gen:cube]\nenvironments: [gen:table]\nclick: x\n");
  const CliRun bad_key = plinth("sweep " + bad + " --db x.db");
  EXPECT_EQ(bad_key.code, 2);
  EXPECT_THAT(bad_key.err, HasSubstr(bad + ": click: unknown key"));
  const CliRun both = plinth("sweep " + one_table + " --objects gen:box --db x.db");
  EXPECT_EQ(both.code, 2);
  EXPECT_THAT(both.err, HasSubstr("--objects and a spec file"));
  const CliRun no_db = plinth("sweep " + one_table);
  EXPECT_EQ(no_db.code, 2);
  EXPECT_THAT(no_db.err, HasSubstr("needs --db FILE or output.db"));
}

// the issue's sweep: all 200 PSB models (longest side 0.2 m) and a broken file on a table and a
// shelf of the shared scenes, a grid of clicks each, from a spec: one row per job, the broken
// model a row with its error and its jobs rows with it, every PSB model's class recorded
TEST(Cli, SweepOfEveryPsbModelOnATableAndAShelf) {
  const auto root = shared_datasets();
  if (!root || !std::filesystem::is_directory(*root / "psb")) {
    GTEST_SKIP() << "shared datasets not found";
  }
  test::write_file("broken.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n");
  const std::string spec = test::write_file("psb.yaml", R"(
objects:
  - path: ${PLINTH_DATASETS}/psb
    longest_side: 0.2
  - broken.off
environments:
  - path: ${PLINTH_DATASETS}/scenes/morse/furnitures/IKEA_table_TORSBY.off
    clicks: grid:0.5
  - path: ${PLINTH_DATASETS}/scenes/morse/furnitures/Shelf_1.off
    clicks: {grid: 0.5, region: {min: [4, 1, 0.70], max: [7, 3, 0.75]}}
placement: {clearance: false}
output: {db: psb.db, jsonl: jobs.jsonl}
)");
  const CliRun run = plinth("sweep " + spec + " --threads 2");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("models       203, 1 failed to load"));
  const std::filesystem::path dir = test::temp_dir();
  // the models: 200 PSB ones with their classes, the broken one with its error
  const CliRun models = plinth("export " + (dir / "psb.db").string() + " --jsonl --table models");
  ASSERT_EQ(models.code, 0) << models.err;
  std::istringstream model_lines(models.out);
  std::set<std::string> classes;
  int model_rows = 0, broken_object = -1;
  for (std::string line; std::getline(model_lines, line); ++model_rows) {
    const nlohmann::json m = nlohmann::json::parse(line);
    const std::string source = m["source"];
    if (source.find("broken.off") != std::string::npos) {
      EXPECT_THAT(m["error"].get<std::string>(), HasSubstr("broken.off"));
      broken_object = m["id"];
    } else if (m["role"] == "object") {
      EXPECT_TRUE(m["error"].is_null()) << source;
      classes.insert(m["class"].get<std::string>());
    }
  }
  EXPECT_EQ(model_rows, 203);
  EXPECT_EQ(classes.size(), 20u);
  ASSERT_GE(broken_object, 0);
  // one row per job, every job once; the broken object's jobs fail with its error, no other
  std::ifstream jobs(dir / "jobs.jsonl");
  std::set<int64_t> ids;
  std::map<int, int> clicks_per_env;
  int64_t rows = 0, failed = 0, found = 0;
  for (std::string line; std::getline(jobs, line); ++rows) {
    const nlohmann::json j = nlohmann::json::parse(line);
    ids.insert(j["id"].get<int64_t>());
    const bool broken = j["object"] == broken_object;
    EXPECT_EQ(!j["error"].is_null(), broken) << line;
    failed += broken ? 1 : 0;
    found += j["placements"].get<int64_t>() > 0 ? 1 : 0;
    if (j["object"] == 0) {
      ++clicks_per_env[j["env"].get<int>()];
    }
  }
  ASSERT_EQ(clicks_per_env.size(), 2u);
  EXPECT_GE(clicks_per_env[0], 4);
  EXPECT_GE(clicks_per_env[1], 2);
  EXPECT_EQ(rows, 201 * (clicks_per_env[0] + clicks_per_env[1]));
  EXPECT_EQ(int64_t(ids.size()), rows);
  EXPECT_EQ(*ids.rbegin(), rows - 1);
  EXPECT_EQ(failed, clicks_per_env[0] + clicks_per_env[1]);
  EXPECT_GT(found, rows / 2);
}

// the same sweep on 1 thread, on 2 threads and as 2 MPI ranks: the same store, times aside
TEST(Cli, SweepUnderMpirunEqualsOneProcess) {
#ifndef PLINTH_MPIEXEC
  GTEST_SKIP() << "plinth was built without MPI";
#else
  const std::string args =
      "sweep --objects gen:cube gen:mug --envs gen:table gen:shelf --clicks grid:0.15 "
      "--no-clearance --batch 8 --db ";

  const std::string one = (test::temp_dir() / "one.db").string(),
                    two = (test::temp_dir() / "two.db").string(),
                    ranks = (test::temp_dir() / "ranks.db").string();
  ASSERT_EQ(plinth(args + one + " --threads 1").code, 0);
  ASSERT_EQ(plinth(args + two + " --threads 2").code, 0);
  // root may run mpirun only when told; two ranks on a machine of any size
  const std::string mpirun = std::string(PLINTH_MPIEXEC) +
                             (geteuid() == 0 ? " --allow-run-as-root" : "") +
                             " --oversubscribe -n 2 ";
  const CliRun mpi = plinth(args + ranks, mpirun);
  ASSERT_EQ(mpi.code, 0) << mpi.out << mpi.err;
  EXPECT_THAT(mpi.out, HasSubstr("2 MPI ranks"));
  const auto jobs = store_rows(one, "jobs");
  EXPECT_GT(jobs.size(), 100u);
  EXPECT_EQ(store_rows(two, "jobs"), jobs);
  EXPECT_EQ(store_rows(ranks, "jobs"), jobs);
  EXPECT_EQ(store_rows(ranks, "models"), store_rows(one, "models"));
  // each rank kept its store, holding every other job
  const auto first = store_rows(ranks + ".rank-1-of-2", "jobs");
  ASSERT_EQ(first.size(), (jobs.size() + 1) / 2);
  EXPECT_EQ(first[1]["id"], 2);
  // a rerun resumes from the rank stores: nothing left to run
  const CliRun again = plinth(args + ranks, mpirun);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_THAT(again.out, HasSubstr("ran          0 (" + std::to_string(jobs.size())));
  // --shard under mpirun, and a store of another sweep: errors from every rank, nothing merged
  const CliRun both = plinth(args + ranks + " --shard 1/2", mpirun);
  EXPECT_NE(both.code, 0);
  EXPECT_THAT(both.err, HasSubstr("--shard and mpirun"));
  const CliRun other = plinth(
      "sweep --objects gen:box --envs gen:table --clicks grid:0.2 --no-clearance --db " + ranks,
      mpirun);
  EXPECT_NE(other.code, 0);
  EXPECT_THAT(other.err, HasSubstr("another sweep"));
  EXPECT_THAT(other.err, HasSubstr("nothing merged"));
  EXPECT_EQ(store_rows(ranks, "jobs"), jobs);
#endif
}

TEST(Cli, ModelsListsEveryGenerator) {
  const CliRun r = plinth("models");
  ASSERT_EQ(r.code, 0);
  for (const char* name : {"gen:cube", "gen:mug", "gen:table", "gen:shelf", "gen:tilted_plane"}) {
    EXPECT_THAT(r.out, HasSubstr(name));
  }
}

TEST(Cli, DemoRunsWithoutTheSharedDatasets) {
  const std::string dir = (test::temp_dir() / "demo").string();
  const CliRun r = plinth("demo --out " + dir);
  // PLINTH_DATASETS is not overridden here: the demo shows real models when the folder exists
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("mug"));
  // the showcase: a sweep, its report and a heatmap, and where to look
  EXPECT_THAT(r.out, HasSubstr("open " + dir + "/report/index.html"));
  for (const char* file : {"/report/index.html", "/heatmap.png", "/heatmap-rejected.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + file)) << file;
  }
  // and again into the same folder: a fresh store, not an error
  EXPECT_EQ(plinth("demo --out " + dir).code, 0);
  const std::string missing = "PLINTH_DATASETS=" + (test::temp_dir() / "none").string() + " ";
  const std::string cmd = missing + std::string(PLINTH_BINARY) + " demo --out " + dir;
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  for (size_t n; (n = fread(buf.data(), 1, buf.size(), pipe)) > 0;) {
    out.append(buf.data(), n);
  }
  EXPECT_EQ(WEXITSTATUS(pclose(pipe)), 0);
  EXPECT_THAT(out, HasSubstr("no shared datasets folder"));
}

TEST(Cli, HeatmapWritesBothMapsAtTheRequestedSizeAndItsGrid) {
  const std::string dir = test::temp_dir().string();
  const CliRun r = plinth(
      "heatmap --object gen:cube:side=0.06 --env gen:plate_with_hole:size=0.5,hole=0.12 "
      "--full-support --resolution 0.02 --size 640 480 --png " +
      dir + "/plate.png --json " + dir + "/plate.json --threads 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("25 x 25 cells of 0.02 m"));
  // both pictures decode at the size asked for (the verdicts' beside the values')
  for (const char* name : {"/plate.png", "/plate-rejected.png"}) {
    const cv::Mat image = cv::imread(dir + name, cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << name;
    EXPECT_EQ(image.cols, 640);
    EXPECT_EQ(image.rows, 480);
  }
  // the grid: rows from the origin, the counts its cells' and the summary's
  std::ifstream in(dir + "/plate.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["width"], 25);
  EXPECT_EQ(j["resolution"], 0.02);
  std::map<std::string, int64_t> tally;
  for (const auto& row : j["rejected_by"]) {
    for (const auto& cell : row) {
      ++tally[cell.get<std::string>()];
    }
  }
  for (const auto& [name, n] : j["counts"].items()) {
    EXPECT_EQ(tally[name], n.get<int64_t>()) << name;
    EXPECT_THAT(r.out, HasSubstr(name + " " + std::to_string(n.get<int64_t>())));
  }
  EXPECT_GT(tally["inclusion"], 0);
  // the other value: feasible poses
  const CliRun yaws = plinth(
      "heatmap --object gen:cube --env gen:table --resolution 0.2 --value "
      "yaws --png " +
      dir + "/yaws.png --rejected-png " + dir + "/why.png --json " + dir + "/yaws.json");
  ASSERT_EQ(yaws.code, 0) << yaws.err;
  std::ifstream yin(dir + "/yaws.json");
  const nlohmann::json y = nlohmann::json::parse(yin);
  EXPECT_EQ(y["value"], "yaws");
  EXPECT_EQ(y["values"][0][0], 24);
  EXPECT_TRUE(std::filesystem::exists(dir + "/why.png"));
}

// SIGTERM stops a heatmap: exit 143, no picture or JSON of part of the cells, no temporary
// store left behind; with --db the cells placed so far are committed for a rerun
TEST(Cli, HeatmapStoppedBySigtermWritesNothingHalfDone) {
  const std::filesystem::path dir = test::temp_dir(), tmp = dir / "tmp";
  std::filesystem::create_directories(tmp);
  const std::string png = (dir / "map.png").string(), json = (dir / "map.json").string();
  const std::string args = "heatmap --object gen:mug --env gen:table --resolution 0.004 --png " +
                           png + " --json " + json;
  const std::string term = "TMPDIR=" + tmp.string() + " timeout --preserve-status -s TERM 3 ";
  const CliRun r = plinth(args, term);
  ASSERT_EQ(r.code, 143) << r.err;
  EXPECT_THAT(r.err, HasSubstr("heatmap stopped by a signal: nothing written"));
  EXPECT_FALSE(std::filesystem::exists(png));
  EXPECT_FALSE(std::filesystem::exists(json));
  EXPECT_TRUE(std::filesystem::is_empty(tmp));
  const std::string db = (dir / "cells.db").string();
  const CliRun kept = plinth(args + " --db " + db, term);
  ASSERT_EQ(kept.code, 143) << kept.err;
  EXPECT_THAT(kept.err, HasSubstr("committed to " + db + ": rerun the same command to resume"));
  EXPECT_FALSE(std::filesystem::exists(png));
  // as many cells in the store as it says it committed
  EXPECT_THAT(kept.err, HasSubstr("; " + std::to_string(store_rows(db).size()) +
                                  " cells of this run committed"));
}

TEST(Cli, HeatmapBadInputExitsTwoAndWritesNothing) {
  const std::string dir = test::temp_dir().string();
  const std::string png = dir + "/bad.png";
  const std::string base = "heatmap --object gen:cube --png " + png;
  struct Case {
    std::string args, message;
  };
  for (const Case& c : {
           Case{"--env " + dir + "/missing.off", "missing.off"},
           Case{"--env gen:table --size 100", "at least 160 pixels"},
           Case{"--env gen:shelf --level 5", "levels are at"},
           Case{"--env gen:table --value best", "--value"},
           Case{"--env gen:table --resolution 0.00001", "cells; at most"},
           Case{"--env gen:table --contact 9,9,9", "gen:cube"},
           Case{"--env gen:table --region 1,0,0,1", "X0 < X1"},
           Case{"--env gen:table --region 5,5,6,6", "does not overlap"},
       }) {
    const CliRun r = plinth(base + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.args;
    EXPECT_FALSE(std::filesystem::exists(png)) << c.args;
  }
}

TEST(Cli, ReportOfASweepAndBadInput) {
  const std::string dir = test::temp_dir().string();
  const std::string db = dir + "/sweep.db";
  ASSERT_EQ(plinth("sweep --objects gen:cube --envs gen:table --clicks grid:0.2 --db " + db).code,
            0);
  const CliRun r = plinth("report " + db + " --out " + dir + "/report --width 320");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("report       " + dir + "/report/index.html"));
  EXPECT_THAT(r.out, HasSubstr("1 heatmaps, 2 cluster renders"));
  const cv::Mat heatmap = cv::imread(dir + "/report/images/heatmap-o0-e0.png");
  ASSERT_FALSE(heatmap.empty());
  EXPECT_EQ(heatmap.cols, 320);
  // not a store; a width out of range; no --out
  for (const std::string& args :
       {"report " + dir + "/none.db --out " + dir + "/x",
        "report " + db + " --out " + dir + "/x --width 10", "report " + db}) {
    const CliRun bad = plinth(args);
    EXPECT_EQ(bad.code, 2) << args;
    EXPECT_FALSE(bad.err.empty()) << args;
  }
  EXPECT_THAT(plinth("report " + dir + "/none.db --out " + dir + "/x").err, HasSubstr("none.db"));
}

}  // namespace
}  // namespace plinth
