// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/psb_classes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/error.h"
#include "engine/result_store.h"
#include "engine/sweep.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// a PSB classification file in the documented format: a parent class without models, leaves
constexpr char kTrainCla[] = R"(PSB 1
3 3

furniture 0 0
table furniture 2
101
3
chair furniture 1
7
)";

constexpr char kCube[] =
    "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n";

// the official layout with a train.cla: root/db/N/mN/mN.off
fs::path official_benchmark() {
  const fs::path root = test::temp_dir() / "benchmark";
  for (int id : {3, 7, 101, 250}) {
    const fs::path dir = root / "db" / std::to_string(id / 100) / ("m" + std::to_string(id));
    fs::create_directories(dir);
    std::ofstream(dir / ("m" + std::to_string(id) + ".off")) << kCube;
  }
  fs::create_directories(root / "classification" / "v1" / "base");
  std::ofstream(root / "classification" / "v1" / "base" / "train.cla") << kTrainCla;
  return root;
}

TEST(PsbClasses, ClassificationFilesListEachModelUnderItsLeafClass) {
  const fs::path root = official_benchmark();
  const auto classes = read_psb_classes(root / "classification" / "v1" / "base" / "train.cla");
  EXPECT_EQ(classes, (std::map<int, std::string>{{3, "table"}, {7, "chair"}, {101, "table"}}));
  // malformed files: errors naming the file and what is wrong
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"PSB 2\n1 1\na 0 1\n1\n", "it does not begin with PSB 1"},
      {"PSB 1\n2 1\na 0 1\n1\n", "class 2 of 2 is missing"},
      {"PSB 1\n1 2\na 0 2\n1\n", "class a lists 2 models but not as many ids"},
      {"PSB 1\n1 2\na 0 1\n1\n", "its classes list 1 models, its header 2"},
      {"PSB 1\n1 1\na 0 x\n", "class a has no model count"},
  };
  for (const auto& [text, expected] : bad) {
    const std::string path = test::write_file("bad.cla", text);
    try {
      read_psb_classes(path);
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(path + ": not a PSB classification file: " + expected));
    }
  }
}

TEST(PsbClasses, TheOfficialLayoutAndFlatNamesGiveTheClass) {
  const fs::path root = official_benchmark();
  EXPECT_EQ(psb_class((root / "db" / "1" / "m101" / "m101.off").string()), "table");
  EXPECT_EQ(psb_class((root / "db" / "0" / "m7" / "m7.off").string()), "chair");
  EXPECT_EQ(psb_class((root / "db" / "2" / "m250" / "m250.off").string()), "");  // not listed
  // a model whose folder does not fit its id is no PSB model
  EXPECT_EQ(psb_class((root / "db" / "3" / "m7" / "m7.off").string()), "");
  // flat folders: <class><k>.off
  EXPECT_EQ(psb_class("/data/psb/desk_chair4.off"), "desk_chair");
  EXPECT_EQ(psb_class("/data/psb/biplane10.off"), "biplane");
  EXPECT_EQ(psb_class("/data/psb/biplane.off"), "");
  EXPECT_EQ(psb_class("/data/psb/42.off"), "");
  EXPECT_EQ(psb_class("/data/m12.off"), "");
  EXPECT_EQ(psb_class("gen:cube"), "");
}

// a sweep over the official layout records each model's class in the models table
TEST(PsbClasses, ASweepRecordsTheClasses) {
  const fs::path root = official_benchmark();
  SweepSpec spec;
  LoadOptions load;
  load.longest_side = 0.1;
  spec.objects = sweep_models(expand_model_paths({(root / "db").string()}, false), load);
  spec.envs = sweep_models({"gen:table"});
  spec.clicks = parse_click_set("0,0,0.75");
  spec.place.clearance = false;
  const fs::path db = test::temp_dir() / "psb.db";
  {
    ResultStore store(db);
    const SweepSummary s = run_sweep(spec, store);
    EXPECT_EQ(s.jobs, 4);
    EXPECT_EQ(s.failed, 0);
  }
  std::ostringstream out;
  export_store(db, "models", true, out);
  std::map<std::string, std::string> class_of;
  std::istringstream in(out.str());
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line);
    class_of[fs::path(j["source"].get<std::string>()).filename().string()] =
        j["class"].is_null() ? "(none)" : j["class"].get<std::string>();
  }
  EXPECT_EQ(class_of["m3.off"], "table");
  EXPECT_EQ(class_of["m7.off"], "chair");
  EXPECT_EQ(class_of["m101.off"], "table");
  EXPECT_EQ(class_of["m250.off"], "(none)");
  EXPECT_EQ(class_of["gen:table"], "(none)");
}

}  // namespace
}  // namespace plinth
