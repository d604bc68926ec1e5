// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/report.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "engine/error.h"
#include "engine/sweep.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

namespace fs = std::filesystem;

// a small sweep's store: two objects and one that is not there, on a table and a shelf
fs::path small_store() {
  SweepSpec spec;
  spec.objects = sweep_models({"gen:cube", "gen:mug", (test::temp_dir() / "missing.off").string()});
  spec.envs = sweep_models({"gen:table", "gen:shelf"});
  spec.clicks = parse_click_set("grid:0.15");
  spec.place.clearance = false;
  const fs::path db = test::temp_dir() / "sweep.db";
  ResultStore store(db);
  run_sweep(spec, store);
  return db;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// the pictures a page shows
std::vector<std::string> image_sources(const std::string& html) {
  std::vector<std::string> out;
  const std::regex img("<img src=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), img); it != std::sregex_iterator();
       ++it) {
    out.push_back((*it)[1]);
  }
  return out;
}

TEST(Report, APageOfTheSweepWithEveryPictureBesideIt) {
  const fs::path db = small_store();
  const fs::path out = test::temp_dir() / "report";
  // a picture of an earlier report, which this one does not show
  fs::create_directories(out / "images");
  std::ofstream(out / "images" / "heatmap-o9-e9.png") << "old";
  const ReportSummary r = write_report(db, out);
  EXPECT_EQ(r.index, out / "index.html");
  // the two objects that load on the table's one view and the shelf's four levels; the four
  // models that load, rendered with their clusters
  EXPECT_EQ(r.heatmaps, 2 * (1 + 4));
  EXPECT_EQ(r.renders, 4);
  EXPECT_EQ(r.rows, r.jobs);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("missing.off"), std::string::npos);
  const std::string html = read_text(r.index);
  // every picture the page shows is there and decodes; no other is left
  const std::vector<std::string> sources = image_sources(html);
  EXPECT_EQ(int(sources.size()), r.heatmaps + r.renders);
  for (const std::string& src : sources) {
    EXPECT_EQ(src.find("://"), std::string::npos) << src;  // nothing fetched from elsewhere
    EXPECT_FALSE(cv::imread((out / src).string()).empty()) << src;
  }
  EXPECT_FALSE(fs::exists(out / "images" / "heatmap-o9-e9.png"));
  // the tables: the models, the paper's Table I, the failed model and its error
  EXPECT_NE(html.find("<!DOCTYPE html>"), std::string::npos);
  EXPECT_NE(html.find("Table I"), std::string::npos);
  EXPECT_NE(html.find("65,371"), std::string::npos);
  EXPECT_NE(html.find("gen:shelf"), std::string::npos);
  EXPECT_NE(html.find("missing.off: no such file"), std::string::npos);
  EXPECT_NE(html.find("placement queries"), std::string::npos);
  EXPECT_NE(html.find("the level at"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);
}

TEST(Report, ThePageIsValidHtmlForTidy) {
  if (!fs::exists("/usr/bin/tidy")) {
    GTEST_SKIP() << "no tidy on this machine (apt-get install tidy)";
  }
  const ReportSummary r = write_report(small_store(), test::temp_dir() / "report");
  // no error and no warning (tidy exits 1 on warnings, 2 on errors)
  const fs::path log = test::temp_dir() / "tidy.txt";
  const int status =
      std::system(("tidy -e -q " + r.index.string() + " > " + log.string() + " 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0) << read_text(log);
  // and a page it would reject is rejected
  const std::string bad = test::write_file("bad.html", "<!DOCTYPE html><html><body><p>x</b>");
  EXPECT_NE(WEXITSTATUS(std::system(("tidy -e -q " + bad + " > /dev/null 2>&1").c_str())), 0);
}

TEST(Report, CapsLimitThePicturesAndTheRestAreATable) {
  const fs::path db = small_store();
  ReportOptions options;
  options.max_heatmaps = 1;
  options.max_renders = 0;
  const ReportSummary r = write_report(db, test::temp_dir() / "capped", options);
  EXPECT_EQ(r.heatmaps, 1);  // the cube on the table
  EXPECT_EQ(r.renders, 0);
  const std::string html = read_text(r.index);
  EXPECT_EQ(image_sources(html).size(), 1u);
  EXPECT_NE(html.find("<th>with a placement</th>"), std::string::npos);
}

TEST(Report, ABadStoreIsAnErrorNamingIt) {
  const fs::path out = test::temp_dir() / "out";
  for (const std::string& db :
       {(test::temp_dir() / "none.db").string(), test::write_file("text.db", "not sqlite\n")}) {
    try {
      write_report(db, out);
      FAIL() << "no error for " << db;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), db);
    }
  }
  EXPECT_FALSE(fs::exists(out / "index.html"));
}

// headless Chromium, when the machine has it (CI installs Debian's chromium)
std::string chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (fs::exists(p)) {
      return p;
    }
  }
  return "";
}

TEST(Report, HeadlessChromiumShowsItWithEveryPictureAndNoConsoleError) {
  const std::string browser = chromium();
  if (browser.empty()) {
    GTEST_SKIP() << "no chromium on this machine (apt-get install chromium)";
  }
  const fs::path db = small_store();
  const fs::path out = test::temp_dir() / "report";
  const ReportSummary r = write_report(db, out);
  const std::string url = "file://" + fs::absolute(r.index).string();
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --hide-scrollbars "
      "--enable-logging=stderr --log-level=0 --user-data-dir=" +
      (test::temp_dir() / "profile").string();
  // the page after its load: every picture loaded, no console message
  const fs::path dom = test::temp_dir() / "dom.html", log = test::temp_dir() / "log.txt";
  ASSERT_EQ(std::system(("timeout 120 " + browser + flags + " --dump-dom " + url + " > " +
                         dom.string() + " 2> " + log.string())
                            .c_str()),
            0)
      << read_text(log);
  const std::string after = read_text(dom);
  const int images = r.heatmaps + r.renders;
  EXPECT_NE(after.find("data-images=\"" + std::to_string(images) + "\""), std::string::npos)
      << after.substr(0, 400);
  EXPECT_NE(after.find("data-broken-images=\"0\""), std::string::npos);
  const std::string messages = read_text(log);
  EXPECT_EQ(messages.find("CONSOLE"), std::string::npos) << messages;
  // (the check itself: a picture taken away is counted and named on the console)
  {
    const fs::path moved = test::temp_dir() / "moved.png";
    const fs::path taken = out / image_sources(read_text(r.index)).front();
    fs::rename(taken, moved);
    ASSERT_EQ(std::system(("timeout 120 " + browser + flags + " --dump-dom " + url + " > " +
                           dom.string() + " 2> " + log.string())
                              .c_str()),
              0);
    EXPECT_NE(read_text(dom).find("data-broken-images=\"1\""), std::string::npos);
    EXPECT_NE(read_text(log).find("CONSOLE"), std::string::npos);
    fs::rename(moved, taken);
  }
  // a screenshot: of the window's size, with the heatmaps' colours in it
  const fs::path shot = test::temp_dir() / "shot.png";
  ASSERT_EQ(std::system(("timeout 120 " + browser + flags +
                         " --window-size=1280,2600 --screenshot=" + shot.string() + " " + url +
                         " > /dev/null 2>&1")
                            .c_str()),
            0);
  const cv::Mat picture = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(picture.empty());
  EXPECT_EQ(picture.cols, 1280);
  EXPECT_EQ(picture.rows, 2600);
  int64_t green = 0;
  std::set<int> shades;
  for (int y = 0; y < picture.rows; ++y) {
    for (int x = 0; x < picture.cols; ++x) {
      const cv::Vec3b c = picture.at<cv::Vec3b>(y, x);
      green += c[1] > 140 && c[0] < 120 && c[2] < 120 ? 1 : 0;
      shades.insert((c[0] / 32) * 64 + (c[1] / 32) * 8 + c[2] / 32);
    }
  }
  EXPECT_GT(green, 20000);        // the cells that hold a placement
  EXPECT_GT(shades.size(), 20u);  // text, tables, renders: not a blank page (1 to 3)
}

}  // namespace
}  // namespace plinth
