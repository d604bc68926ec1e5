// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/error.h"
#include "engine/file_bytes.h"
#include "engine/heatmap.h"
#include "engine/heatmap_image.h"
#include "engine/render.h"
#include "engine/report_assets.h"
#include "engine/result_store.h"
#include "engine/sweep.h"
#include "kernels/parallel_for.h"

namespace plinth {
namespace {

// the paper's Table I (Harada et al., a 3.2 GHz CPU): model, triangles, clustering seconds
struct PaperRow {
  const char* model;
  int64_t triangles;
  double seconds;
};
constexpr PaperRow kTableI[] = {
    {"mug", 3450, 0.2}, {"duck", 13550, 1.14}, {"dog", 3220, 0.18}, {"environment", 65371, 18.0}};

// text made safe for HTML
std::string esc(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// a number with `digits` after the point
std::string fixed(double x, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, x);
  return text;
}

// a count with thousands separated
std::string count(int64_t n) {
  std::string digits = std::to_string(n < 0 ? -n : n), out;
  for (size_t k = 0; k < digits.size(); ++k) {
    if (k > 0 && (digits.size() - k) % 3 == 0) {
      out += ',';
    }
    out += digits[k];
  }
  return n < 0 ? "-" + out : out;
}

// the file name of a source, the whole source as its title
std::string source_cell(const std::string& source) {
  const std::string name = std::filesystem::path(source).filename().string();
  return "<span title=\"" + esc(source) + "\">" + esc(name.empty() ? source : name) + "</span>";
}

// a click set as a reader says it
std::string click_set_words(const ClickSet& set) {
  std::ostringstream out;
  out.precision(4);
  switch (set.kind) {
    case ClickSet::Kind::kGrid:
      out << "a grid of " << set.spacing << " m";
      break;
    case ClickSet::Kind::kRandom:
      out << set.count << " random per environment (seed " << set.seed << ")";
      break;
    case ClickSet::Kind::kPoints:
      out << set.points.size() << " given points";
      break;
  }
  if (set.kind != ClickSet::Kind::kPoints) {
    out << ", on faces up to " << set.max_slope * 180 / M_PI << " degrees steep";
  }
  if (set.region) {
    out << ", within a region";
  }
  return out.str();
}

// the q-quantile of xs (sorted in place)
double quantile(std::vector<double>& xs, double q) {
  if (xs.empty()) {
    return std::nan("");
  }
  std::sort(xs.begin(), xs.end());
  return xs[size_t(std::lround(q * double(xs.size() - 1)))];
}

// the page's head, with its style, and its tail, with the check that every picture loaded
// (reports/report.css and reports/report.js, embedded at build time)
std::string page_head() {
  return std::string(
             "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
             "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
             "<title>plinth report</title>\n<style>\n") +
         kReportCss + "</style>\n</head>\n<body>\n<p id=\"broken\"></p>\n";
}

std::string page_tail() {
  return std::string("<script>\n") + kReportJs + "</script>\n</body>\n</html>\n";
}

// a model's source by id, or "#id" when the store has no row of it
std::string model_name(const std::vector<const ModelRow*>& list, int32_t id) {
  return size_t(id) < list.size() && list[size_t(id)] ? list[size_t(id)]->source
                                                      : "#" + std::to_string(id);
}

// a report being written: what the store holds, the pictures made of it, and the page's sections
class ReportWriter {
 public:
  ReportWriter(const std::filesystem::path& db_path, const std::filesystem::path& out_dir,
               const ReportOptions& report_options)
      : db(db_path), out(out_dir), options(report_options) {}

  // read the store, make the pictures, write the page last
  ReportSummary write() {
    read_store();
    clear_folder();
    load_models();
    draw_heatmaps();
    draw_renders();
    std::ostringstream html;
    html << page_head();
    header(html);
    sweep_section(html);
    models_section(html);
    outcome_section(html);
    timing_section(html);
    figures_section(html);
    failures_section(html);
    html << page_tail();
    summary.index = out / "index.html";
    write_file_atomically(summary.index.string(), html.str());
    return summary;
  }

 private:
  void read_store();
  void clear_folder();
  void load_models();
  void draw_heatmaps();
  void draw_renders();
  void header(std::ostream& html) const;
  void sweep_section(std::ostream& html) const;
  void models_section(std::ostream& html) const;
  void outcome_section(std::ostream& html) const;
  void timing_section(std::ostream& html) const;
  void figures_section(std::ostream& html) const;
  void failures_section(std::ostream& html) const;

  const std::filesystem::path db, out;
  const ReportOptions options;
  ReportSummary summary;
  // the store: its rows, the models by role and id, its description of the sweep
  std::vector<JobRow> jobs;
  std::vector<ModelRow> models;
  std::vector<const ModelRow*> objects, envs;
  nlohmann::json described;
  // the jobs by (object, environment) pair, their verdicts and rejections
  std::map<std::pair<int32_t, int32_t>, std::vector<size_t>> pairs;
  std::array<int64_t, kCellVerdicts> verdicts{};
  std::array<int64_t, kPlacementTests> rejected{};
  int64_t found = 0, failed = 0;
  // the models loaded again, and the pictures
  std::vector<SweepModel> object_specs, env_specs;
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0, 0, -1);
  std::optional<ClickSet> sweep_clicks;
  std::vector<std::pair<int32_t, int32_t>> pictured;
  std::vector<std::pair<bool, int32_t>> rendered;  // (is_env, id)
  std::vector<std::shared_ptr<const PlacementModel>> env_models, object_models;
  std::vector<std::vector<std::pair<std::string, std::string>>> heatmap_files;  // (file, caption)
  std::vector<std::string> render_files;
};

// the rows, the models and the description; the jobs by pair, their verdicts
void ReportWriter::read_store() {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(db, ec)) {
    throw InputError(db.string(), "no such result store");
  }
  const ResultStore store(db);
  if (store.value("fingerprint").empty()) {
    throw InputError(db.string(), "the result store holds no sweep");
  }
  jobs = store.jobs();
  models = store.models();
  summary.rows = int64_t(jobs.size());
  summary.jobs = std::stoll(store.value("jobs"));
  if (!store.value("spec").empty()) {
    described = nlohmann::json::parse(store.value("spec"), nullptr, false);
  }
  // the models by role and id
  for (const ModelRow& m : models) {
    auto& list = m.role == "object" ? objects : envs;
    if (size_t(m.id) >= list.size()) {
      list.resize(size_t(m.id) + 1, nullptr);
    }
    list[size_t(m.id)] = &m;
  }

  // the jobs by (object, environment) pair, and each one's verdict
  for (size_t k = 0; k < jobs.size(); ++k) {
    const JobRow& j = jobs[k];
    if (!j.error.empty()) {
      ++failed;
      continue;
    }
    pairs[{j.object, j.env}].push_back(k);
    ++verdicts[size_t(job_verdict(j))];
    found += j.has_best ? 1 : 0;
    for (int t = 0; t < kPlacementTests; ++t) {
      rejected[size_t(t)] += j.rejected[size_t(t)];
    }
  }
}

// the folder, made if missing, without an earlier report's pictures
void ReportWriter::clear_folder() {
  // the folder and its pictures' folder
  std::error_code ec;
  std::filesystem::create_directories(out / "images", ec);
  if (ec) {
    throw InputError(out.string(), "cannot make the report's folder: " + ec.message());
  }

  // (the pictures of an earlier report in this folder go: the page lists only this one's)
  for (const auto& entry : std::filesystem::directory_iterator(out / "images", ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".png" &&
        (name.rfind("heatmap-", 0) == 0 || name.rfind("clusters-", 0) == 0)) {
      std::filesystem::remove(entry.path(), ec);
    }
  }
}

// the models to picture, loaded again as the description says
void ReportWriter::load_models() {
  // the models to load again: the environments of the pictured pairs, the rendered models
  if (described.is_object()) {
    try {
      for (const nlohmann::json& m : described.at("objects")) {
        object_specs.push_back(sweep_model_from_json(m));
      }
      for (const nlohmann::json& m : described.at("envs")) {
        env_specs.push_back(sweep_model_from_json(m));
      }
      const auto g = described.at("gravity").get<std::vector<double>>();
      gravity_W = Eigen::Vector3d(g.at(0), g.at(1), g.at(2));
      sweep_clicks = click_set_from_json(described.at("clicks"));
    } catch (const std::exception& e) {
      summary.notes.push_back(std::string("the store's description of its sweep is unreadable (") +
                              e.what() + "): no pictures");
      object_specs.clear();
      env_specs.clear();
    }
  } else {
    summary.notes.push_back(
        "the store holds no description of its models (made by an older plinth): no pictures");
  }
  for (const auto& [pair, list] : pairs) {
    if (int(pictured.size()) < options.max_heatmaps && size_t(pair.second) < env_specs.size()) {
      pictured.push_back(pair);
    }
  }
  // (environments first, then objects, up to the cap)
  for (size_t e = 0; e < env_specs.size() && int(rendered.size()) < options.max_renders; ++e) {
    rendered.emplace_back(true, int32_t(e));
  }
  for (size_t o = 0; o < object_specs.size() && int(rendered.size()) < options.max_renders; ++o) {
    rendered.emplace_back(false, int32_t(o));
  }
  env_models.resize(env_specs.size());
  object_models.resize(object_specs.size());
  std::vector<std::string> env_errors(env_specs.size()), object_errors(object_specs.size());
  std::vector<std::pair<bool, int32_t>> wanted = rendered;
  for (const auto& [o, e] : pictured) {
    wanted.emplace_back(true, e);
  }
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  parallel_for(size_t(0), wanted.size(), [&](size_t k) {
    const auto [is_env, id] = wanted[k];
    const SweepModel& spec = is_env ? env_specs[size_t(id)] : object_specs[size_t(id)];
    try {
      (is_env ? env_models : object_models)[size_t(id)] = load_sweep_model(spec, options.cache_dir);
    } catch (const std::exception& e) {
      (is_env ? env_errors : object_errors)[size_t(id)] = e.what();
    }
  });
  for (size_t e = 0; e < env_errors.size(); ++e) {
    if (!env_errors[e].empty()) {
      summary.notes.push_back("environment " + env_specs[e].source +
                              " did not load again: " + env_errors[e]);
    }
  }
  for (size_t o = 0; o < object_errors.size(); ++o) {
    if (!object_errors[o].empty()) {
      summary.notes.push_back("object " + object_specs[o].source +
                              " did not load again: " + object_errors[o]);
    }
  }
}

// each pictured pair's clicks over its environment's views
void ReportWriter::draw_heatmaps() {
  // the heatmaps: each environment's views once (from above, or one per supporting level when
  // it has a few, as a shelf does), each pair's clicks over each view they lie in
  HeatmapImageOptions image_options;
  image_options.width = options.image_width;
  struct EnvView {
    TopView view;
    HeatmapLayout layout;
    Image base;
  };
  std::map<int32_t, std::vector<EnvView>> views;
  heatmap_files.resize(pictured.size());
  for (size_t k = 0; k < pictured.size(); ++k) {
    const auto [o, e] = pictured[k];
    const auto& env = env_models[size_t(e)];
    if (!env) {
      continue;
    }
    if (!views.count(e)) {
      const std::vector<double> levels =
          supporting_levels(*env, gravity_W, 30.0 * M_PI / 180.0, 0.01);
      std::vector<TopView> list;
      if (levels.size() >= 2 && levels.size() <= 6) {
        for (const double level : levels) {
          list.push_back(top_view(*env, gravity_W, level));
        }
      } else {
        list.push_back(top_view(*env, gravity_W));
      }
      for (const TopView& view : list) {
        EnvView v{view, heatmap_layout(view, image_options), {}};
        v.base = render_top_view(*env, view, v.layout);
        views[e].push_back(std::move(v));
      }
    }
    // a grid's clicks as cells of its spacing, other clicks as small squares
    const ClickSet& clicks = env_specs[size_t(e)].clicks ? *env_specs[size_t(e)].clicks
                             : sweep_clicks              ? *sweep_clicks
                                                         : ClickSet{};
    for (size_t l = 0; l < views[e].size(); ++l) {
      const EnvView& v = views[e][l];
      // the clicks this view sees: on its level, between its floor and its cut
      std::vector<Eigen::Vector3d> p_W;
      std::vector<CellVerdict> marks;
      for (const size_t j : pairs[{o, e}]) {
        const double h = jobs[j].p_WClick.dot(v.view.up_W);
        if (h >= v.view.floor && h < v.view.cut) {
          p_W.push_back(jobs[j].p_WClick);
          marks.push_back(job_verdict(jobs[j]));
        }
      }
      if (p_W.empty()) {
        continue;
      }
      const double mark =
          clicks.kind == ClickSet::Kind::kGrid
              ? 0.8 * clicks.spacing
              : 0.015 * std::max(v.view.hi.x() - v.view.lo.x(), v.view.hi.y() - v.view.lo.y());
      const std::string file = "images/heatmap-o" + std::to_string(o) + "-e" + std::to_string(e) +
                               (v.view.level ? "-l" + std::to_string(l) : "") + ".png";
      write_png((out / file).string(),
                point_verdict_image(v.view, v.layout, v.base, p_W, marks, mark));
      const auto held = std::count(marks.begin(), marks.end(), CellVerdict::kNone);
      heatmap_files[k].emplace_back(
          file, (v.view.level ? "the level at " + fixed(*v.view.level, 3) + " m: " : "") +
                    std::to_string(held) + " of " + std::to_string(marks.size()) +
                    " clicks hold it");
      ++summary.heatmaps;
    }
  }
}

// the models with their clusters
void ReportWriter::draw_renders() {
  // the cluster renders
  render_files.resize(rendered.size());
  for (size_t k = 0; k < rendered.size(); ++k) {
    const auto [is_env, id] = rendered[k];
    const auto& m = (is_env ? env_models : object_models)[size_t(id)];
    if (!m) {
      continue;
    }
    RenderOptions ro;
    ro.width = options.image_width / 2 + 80;
    ro.height = ro.width * 3 / 4;
    render_files[k] =
        std::string("images/clusters-") + (is_env ? "e" : "o") + std::to_string(id) + ".png";
    write_png((out / render_files[k]).string(),
              render_clusters(m->model().mesh, m->clusters().face_cluster, ro));
    ++summary.renders;
  }
}

// the title and the store
void ReportWriter::header(std::ostream& html) const {
  // the page
  const std::time_t now = std::time(nullptr);
  char when[64];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  html << "<h1>plinth report</h1>\n<p>Store <code>" << esc(db.string()) << "</code>, written "
       << when << ".</p>\n";
}

// the sweep: jobs, rows, found, failed, clicks, switches, notes
void ReportWriter::sweep_section(std::ostream& html) const {
  // the sweep
  html << "<h2>Sweep</h2>\n<table>\n"
       << "<tr><th class=\"l\">jobs</th><td>" << count(summary.jobs) << "</td></tr>\n"
       << "<tr><th class=\"l\">in the store</th><td>" << count(summary.rows) << " ("
       << fixed(100.0 * double(summary.rows) / double(std::max<int64_t>(1, summary.jobs)), 1)
       << "%)</td></tr>\n"
       << "<tr><th class=\"l\">with a placement</th><td>" << count(found) << "</td></tr>\n"
       << "<tr><th class=\"l\">failed</th><td>" << count(failed) << "</td></tr>\n"
       << "<tr><th class=\"l\">objects, environments</th><td>" << objects.size() << ", "
       << envs.size() << "</td></tr>\n";
  if (sweep_clicks) {
    html << "<tr><th class=\"l\">clicks</th><td>" << esc(click_set_words(*sweep_clicks))
         << "</td></tr>\n";
  }
  if (described.is_object()) {
    for (const char* key : {"yaw_steps", "all", "full_support", "click_only", "robot"}) {
      if (described.contains(key)) {
        html << "<tr><th class=\"l\">" << key << "</th><td>" << esc(described[key].dump())
             << "</td></tr>\n";
      }
    }
  }
  html << "</table>\n";
  for (const std::string& note : summary.notes) {
    html << "<p class=\"note\">" << esc(note) << "</p>\n";
  }
}

// every model, and the paper's Table I beside the nearest sizes
void ReportWriter::models_section(std::ostream& html) const {
  // the models
  html << "<h2>Models and their clustering</h2>\n<table>\n<tr><th class=\"l\">role</th><th>id</th>"
          "<th class=\"l\">model</th><th class=\"l\">class</th><th>triangles</th><th>clusters</th>"
          "<th>load ms</th><th>clustering ms</th><th class=\"l\">cache</th>"
          "<th class=\"l\">error</th></tr>\n";
  for (const ModelRow& m : models) {
    html << "<tr><td class=\"l\">" << esc(m.role) << "</td><td>" << m.id << "</td><td class=\"l\">"
         << source_cell(m.source) << "</td><td class=\"l\">" << esc(m.model_class) << "</td>";
    if (m.error.empty()) {
      html << "<td>" << count(m.triangles) << "</td><td>" << count(m.clusters) << "</td><td>"
           << fixed(m.load_s * 1e3, 1) << "</td><td>" << fixed(m.cluster_s * 1e3, 1)
           << "</td><td class=\"l\">" << esc(m.cache) << "</td><td></td>";
    } else {
      html << "<td></td><td></td><td></td><td></td><td></td><td class=\"l error\">" << esc(m.error)
           << "</td>";
    }
    html << "</tr>\n";
  }
  html << "</table>\n";
  // beside the paper's Table I: the model of the sweep nearest each of its sizes
  html << "<p>The paper's Table I (Harada et al., a 3.2 GHz CPU) beside the model of this sweep "
          "nearest each size that was clustered here (not taken from the cache):</p>\n"
          "<table>\n<tr><th class=\"l\">paper's model</th><th>triangles</th><th>paper s</th>"
          "<th class=\"l\">nearest here</th><th>triangles</th><th>plinth ms</th>"
          "<th>per triangle, times faster</th></tr>\n";
  for (const PaperRow& row : kTableI) {
    const ModelRow* nearest = nullptr;
    for (const ModelRow& m : models) {
      if (m.error.empty() && m.cluster_s > 0 &&
          (!nearest ||
           std::abs(m.triangles - row.triangles) < std::abs(nearest->triangles - row.triangles))) {
        nearest = &m;
      }
    }
    html << "<tr><td class=\"l\">" << row.model << "</td><td>" << count(row.triangles)
         << "</td><td>" << fixed(row.seconds, 2) << "</td>";
    if (nearest) {
      const double speedup =
          (row.seconds / double(row.triangles)) /
          (nearest->cluster_s / double(std::max<int64_t>(1, nearest->triangles)));
      html << "<td class=\"l\">" << source_cell(nearest->source) << "</td><td>"
           << count(nearest->triangles) << "</td><td>" << fixed(nearest->cluster_s * 1e3, 2)
           << "</td><td>" << fixed(speedup, 0) << "</td>";
    } else {
      html << "<td class=\"l\" colspan=\"4\">none clustered in this run</td>";
    }
    html << "</tr>\n";
  }
  html << "</table>\n";
}

// where the jobs ended and what each test rejected
void ReportWriter::outcome_section(std::ostream& html) const {
  // the rejections
  const int64_t judged = std::max<int64_t>(1, summary.rows - failed);
  html << "<h2>Where the jobs ended</h2>\n<table>\n<tr><th class=\"l\">verdict (the last test "
          "a candidate reached)</th><th>jobs</th><th class=\"l\"></th></tr>\n";
  for (int v = 0; v < kCellVerdicts; ++v) {
    if (CellVerdict(v) == CellVerdict::kNoSurface) {
      continue;
    }
    html << "<tr><td class=\"l\">" << cell_verdict_name(CellVerdict(v)) << "</td><td>"
         << count(verdicts[size_t(v)]) << "</td><td class=\"l bar-cell\"><div class=\"bar\" "
         << "style=\"width:" << fixed(300.0 * double(verdicts[size_t(v)]) / double(judged), 0)
         << "px\"></div></td></tr>\n";
  }
  html << "</table>\n<table>\n<tr><th class=\"l\">test</th><th>candidates rejected</th></tr>\n";
  for (int t = 0; t < kPlacementTests; ++t) {
    html << "<tr><td class=\"l\">" << placement_test_name(PlacementTest(t)) << "</td><td>"
         << count(rejected[size_t(t)]) << "</td></tr>\n";
  }
  html << "</table>\n";
}

// the stages' times
void ReportWriter::timing_section(std::ostream& html) const {
  // the stage timings
  double load_s = 0, cluster_s = 0;
  for (const ModelRow& m : models) {
    load_s += m.load_s;
    cluster_s += m.cluster_s;
  }
  std::vector<double> query_s;
  for (const JobRow& j : jobs) {
    if (j.error.empty() && std::isfinite(j.time_s)) {
      query_s.push_back(j.time_s);
    }
  }
  double total_query = 0;
  for (const double t : query_s) {
    total_query += t;
  }
  const double mean = query_s.empty() ? std::nan("") : total_query / double(query_s.size());
  const double p50 = quantile(query_s, 0.5), p95 = quantile(query_s, 0.95),
               worst = quantile(query_s, 1.0);
  html << "<h2>Stage timings</h2>\n<table>\n<tr><th class=\"l\">stage</th><th>total s</th>"
          "<th>mean ms</th><th>median ms</th><th>95% ms</th><th>max ms</th></tr>\n"
       << "<tr><td class=\"l\">loading and repair</td><td>" << fixed(load_s, 2) << "</td><td>"
       << fixed(1e3 * load_s / double(std::max<size_t>(1, models.size())), 1)
       << "</td><td></td><td></td><td></td></tr>\n"
       << "<tr><td class=\"l\">clustering</td><td>" << fixed(cluster_s, 2) << "</td><td>"
       << fixed(1e3 * cluster_s / double(std::max<size_t>(1, models.size())), 1)
       << "</td><td></td><td></td><td></td></tr>\n"
       << "<tr><td class=\"l\">placement queries</td><td>" << fixed(total_query, 2) << "</td><td>"
       << fixed(mean * 1e3, 2) << "</td><td>" << fixed(p50 * 1e3, 2) << "</td><td>"
       << fixed(p95 * 1e3, 2) << "</td><td>" << fixed(worst * 1e3, 2) << "</td></tr>\n"
       << "</table>\n<p>Times are each stage's own wall time on one thread, summed over the "
          "sweep's models and jobs.</p>\n";
}

// the heatmaps (the other pairs as a table) and the cluster renders
void ReportWriter::figures_section(std::ostream& html) const {
  // the heatmaps, then the other pairs as a table
  html << "<h2>Where each object went</h2>\n<p>Each click of the sweep over the environment "
          "seen from above, coloured by its verdict.</p>\n<div class=\"figs\">\n";
  for (size_t k = 0; k < pictured.size(); ++k) {
    const auto [o, e] = pictured[k];
    for (const auto& [file, caption] : heatmap_files[k]) {
      html << "<figure><img src=\"" << file << "\" width=\"" << options.image_width
           << "\" alt=\"clicks of object " << o << " on environment " << e << "\"><figcaption>"
           << source_cell(model_name(objects, o)) << " on " << source_cell(model_name(envs, e))
           << ", " << esc(caption) << "</figcaption></figure>\n";
    }
  }
  html << "</div>\n";
  if (pairs.size() > pictured.size()) {
    html << "<table>\n<tr><th class=\"l\">object</th><th class=\"l\">environment</th>"
            "<th>clicks</th><th>with a placement</th></tr>\n";
    for (const auto& [pair, list] : pairs) {
      if (std::find(pictured.begin(), pictured.end(), pair) != pictured.end()) {
        continue;
      }
      const auto held =
          std::count_if(list.begin(), list.end(), [&](size_t j) { return jobs[j].has_best; });
      html << "<tr><td class=\"l\">" << source_cell(model_name(objects, pair.first))
           << "</td><td class=\"l\">" << source_cell(model_name(envs, pair.second)) << "</td><td>"
           << list.size() << "</td><td>" << held << "</td></tr>\n";
    }
    html << "</table>\n";
  }

  // the cluster renders
  html << "<h2>Clusters</h2>\n<div class=\"figs\">\n";
  for (size_t k = 0; k < rendered.size(); ++k) {
    if (render_files[k].empty()) {
      continue;
    }
    const auto [is_env, id] = rendered[k];
    const auto& m = (is_env ? env_models : object_models)[size_t(id)];
    html << "<figure><img src=\"" << render_files[k] << "\" width=\""
         << options.image_width / 2 + 80 << "\" alt=\"clusters of " << esc(m->model().source)
         << "\"><figcaption>" << source_cell(m->model().source) << ": "
         << m->clusters().clusters.size() << " clusters, " << count(m->model().mesh.F.rows())
         << " triangles</figcaption></figure>\n";
  }
  html << "</div>\n";
}

// the failed models and jobs
void ReportWriter::failures_section(std::ostream& html) const {
  // what failed
  html << "<h2>Failures</h2>\n";
  int64_t failed_models = 0;
  for (const ModelRow& m : models) {
    if (!m.error.empty()) {
      if (failed_models++ == 0) {
        html << "<table>\n<tr><th class=\"l\">model</th><th class=\"l\">error</th></tr>\n";
      }
      html << "<tr><td class=\"l\">" << esc(m.role) << " " << source_cell(m.source)
           << "</td><td class=\"l error\">" << esc(m.error) << "</td></tr>\n";
    }
  }
  html << (failed_models > 0 ? "</table>\n" : "<p>Every model loaded.</p>\n");
  int listed = 0;
  for (const JobRow& j : jobs) {
    if (j.error.empty() || j.error.rfind("the object did not load", 0) == 0 ||
        j.error.rfind("the environment did not load", 0) == 0) {
      continue;
    }
    if (listed++ == 0) {
      html << "<table>\n<tr><th>job</th><th class=\"l\">error</th></tr>\n";
    }
    if (listed <= 100) {
      html << "<tr><td>" << j.id << "</td><td class=\"l error\">" << esc(j.error) << "</td></tr>\n";
    }
  }
  if (listed > 0) {
    html << "</table>\n";
  }
  if (listed > 100) {
    html << "<p>and " << listed - 100 << " more failed jobs.</p>\n";
  }
}

}  // namespace

ReportSummary write_report(const std::filesystem::path& db, const std::filesystem::path& out,
                           const ReportOptions& options) {
  return ReportWriter(db, out, options).write();
}

}  // namespace plinth
