// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/cli/demo.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "datasets/generated/generated_models.h"
#include "engine/clusters.h"
#include "engine/error.h"
#include "engine/heatmap.h"
#include "engine/heatmap_image.h"
#include "engine/model.h"
#include "engine/model_summary.h"
#include "engine/placement.h"
#include "engine/report.h"
#include "engine/sweep.h"

namespace plinth {
namespace {

struct DemoItem {
  std::string label;
  std::string source;
  LoadOptions options;
};

// one table row: what loaded, how big, whether closed, its clusters, what was repaired
bool print_row(const DemoItem& item, std::ostream& out) {
  char line[640];
  const auto start = std::chrono::steady_clock::now();
  try {
    const Model m = load_model(item.source, item.options);
    const double load_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const ClusteredModel c = cluster_model(m.mesh);
    const std::string closed =
        m.stats.closed ? "yes, genus " + std::to_string(m.stats.genus.value_or(0)) : "no";
    std::snprintf(line, sizeof line, "%-34s %-22s %8lld %-13s %10.4g %11s %8.1f %8zu %8.1f  %s\n",
                  item.label.c_str(), m.format.c_str(), static_cast<long long>(m.stats.triangles),
                  closed.c_str(), m.stats.area,
                  m.stats.volume ? std::to_string(*m.stats.volume).c_str() : "-", load_ms,
                  c.clusters.size(), c.time_s * 1e3, repairs_text(m.repairs).c_str());
    out << line;
    return true;
  } catch (const InputError& e) {
    out << item.label << ": error: " << e.what() << "\n";
    return false;
  }
}

// one placement query and its best answer
bool print_placement(const std::string& label, const std::string& object, const std::string& env,
                     const Eigen::Vector3d& click, std::ostream& out) {
  char line[400];
  try {
    const auto o = load_placement_model(object);
    const auto e = load_placement_model(env);
    PlacementOptions options;
    options.all = true;
    const PlacementResult r = place(*o, *e, click, options);
    std::snprintf(line, sizeof line, "%-28s %5lld %5zu %8.2f  ", label.c_str(),
                  static_cast<long long>(r.candidates), r.placements.size(), r.time_s * 1e3);
    out << line;
    if (r.placements.empty()) {
      out << "none: " << r.note << "\n";
    } else {
      const Placement& p = r.placements[0];
      const Eigen::Vector3d t = p.X_WO.translation();
      const auto hangs =
          std::count_if(r.placements.begin(), r.placements.end(),
                        [](const Placement& q) { return q.kind == PlacementKind::kHang; });
      std::snprintf(line, sizeof line,
                    "%s at [%.3f, %.3f, %.3f], margin %.1f mm; %ld of them hang\n",
                    placement_kind_name(p.kind), t.x(), t.y(), t.z(), p.margin * 1e3, long(hangs));
      out << line;
    }
    return true;
  } catch (const InputError& e) {
    out << object << " on " << env << ": error: " << e.what() << "\n";
    return false;
  }
}

// the showcase's sweep, its report and a heatmap, written into `dir`
bool showcase(const std::optional<std::filesystem::path>& datasets,
              const std::filesystem::path& dir, std::ostream& out) {
  try {
    // a fresh folder and store
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      throw InputError(dir.string(), "cannot make the demo's folder: " + ec.message());
    }
    const std::filesystem::path db = dir / "sweep.db";
    remove_store(db);
    // generated objects (and two YCB scans) on three generated environments, a grid of clicks
    SweepSpec spec;
    spec.objects = sweep_models({"gen:cube:side=0.06", "gen:mug", "gen:l_shape"});
    if (datasets) {
      for (const char* ycb : {"ycb/025_mug.ply", "ycb/003_cracker_box.ply"}) {
        spec.objects.push_back(sweep_models({(*datasets / ycb).string()})[0]);
      }
    }
    spec.envs = sweep_models({"gen:table", "gen:shelf", "gen:plate_with_hole:size=0.5,hole=0.12"});
    spec.clicks = parse_click_set("grid:0.1");
    spec.place.clearance = false;
    SweepSummary s;
    {
      ResultStore store(db);
      s = run_sweep(spec, store);
    }
    char line[256];
    std::snprintf(line, sizeof line,
                  "%lld jobs (%zu objects x 3 environments x a 10 cm grid of clicks) in %.2f s, "
                  "%lld with a placement\n",
                  static_cast<long long>(s.jobs), spec.objects.size(), s.time_s,
                  static_cast<long long>(s.found));
    out << "\nsweep (plinth sweep --objects ... --envs ... --clicks grid:0.1)\n" << line;
    // its report
    ReportOptions report_options;
    report_options.image_width = 400;
    const ReportSummary r = write_report(db, dir / "report", report_options);
    // and the heatmap of a cube on the plate with full support
    HeatmapOptions h;
    h.resolution = 0.01;
    h.place.full_support = true;
    const std::shared_ptr<const PlacementModel> env =
        load_placement_model("gen:plate_with_hole:size=0.5,hole=0.12");
    const Heatmap map = compute_heatmap(load_placement_model("gen:cube:side=0.06"), env, h);
    const HeatmapLayout layout = heatmap_layout(map.view, {500, 0});
    const Image view = render_top_view(*env, map.view, layout);
    write_png((dir / "heatmap.png").string(), value_image(map, layout, view));
    write_png((dir / "heatmap-rejected.png").string(), verdict_image(map, layout, view));
    out << "\nheatmap (plinth heatmap --object gen:cube:side=0.06 --env "
           "gen:plate_with_hole:size=0.5,hole=0.12 --full-support --resolution 0.01)\n"
        << map.counts[size_t(CellVerdict::kNone)] << " of " << map.width * map.height
        << " cells hold the cube, " << map.counts[size_t(CellVerdict::kInclusion)]
        << " overhang an edge or the hole, " << map.counts[size_t(CellVerdict::kNoSurface)]
        << " have no surface\n";
    out << "\nopen " << r.index.string() << "\n  and  " << (dir / "heatmap.png").string() << ", "
        << (dir / "heatmap-rejected.png").string() << "\n";
    return true;
  } catch (const std::exception& e) {
    out << "demo sweep: error: " << e.what() << "\n";
    return false;
  }
}

}  // namespace

int run_demo(const std::optional<std::filesystem::path>& datasets, const std::filesystem::path& dir,
             std::ostream& out) {
  char header[256];
  std::snprintf(header, sizeof header, "%-34s %-22s %8s %-13s %10s %11s %8s %8s %8s  %s\n", "model",
                "format", "tris", "closed", "area m2", "volume m3", "load ms", "clusters",
                "clust ms", "repairs");

  // every generated model, as tests know them
  out << "plinth demo: load, repair, measure and cluster models, and place objects\n\n"
      << "generated models (datasets/generated)\n"
      << header;
  bool ok = true;
  for (const gen::GeneratorInfo& g : gen::generators()) {
    ok = print_row({g.name, "gen:" + g.name, {}}, out) && ok;
  }

  // a few real ones of each kind, when the shared folder is there
  if (!datasets) {
    out << "\nno shared datasets folder (set PLINTH_DATASETS): real models skipped\n";
  } else {
    const std::filesystem::path& d = *datasets;
    LoadOptions psb;
    psb.longest_side = 0.3;  // PSB models have no units
    const std::vector<DemoItem> real = {
        {"ycb/025_mug.ply", (d / "ycb/025_mug.ply").string(), {}},
        {"ycb/003_cracker_box.ply", (d / "ycb/003_cracker_box.ply").string(), {}},
        {"objects/duck.obj", (d / "objects/duck.obj").string(), {}},
        {"psb/table0.off (longest side 0.3)", (d / "psb/table0.off").string(), psb},
        {"psb/fish0.off (longest side 0.3)", (d / "psb/fish0.off").string(), psb},
        {"scenes/kiva_pod.stl", (d / "scenes/kiva_pod.stl").string(), {}},
        {"morse/furnitures/basic_desk.off",
         (d / "scenes/morse/furnitures/basic_desk.off").string(),
         {}},
        {"clouds/table_scene_mug_stereo...",
         (d / "clouds/table_scene_mug_stereo_textured.pcd").string(),
         {}},
    };
    out << "\nreal models (" << d.string() << ")\n" << header;
    for (const DemoItem& item : real) {
      ok = print_row(item, out) && ok;
    }
  }
  // placements on the paper's analytic cases
  out << "\nplacements (plinth place --all; the best one)\n"
      << "object on environment        cands found  time ms  best\n";
  ok = print_placement("cube on table", "gen:cube", "gen:table", {0.1, 0.05, 0.75}, out) && ok;
  ok = print_placement("L-shape on table", "gen:l_shape", "gen:table", {0.0, 0.0, 0.75}, out) && ok;
  ok = print_placement("box on a narrow ledge", "gen:box:x=0.2,y=0.1,z=0.08", "gen:wall_ledge",
                       {0.0, -0.025, 0.3}, out) &&
       ok;
  ok = print_placement("mug on a 1 cm bar", "gen:mug:handle_low=0.02,handle_high=0.09",
                       "gen:bar_on_posts:bar=0.01,post=0.01", {0.05, 0.0, 0.3}, out) &&
       ok;
  ok = showcase(datasets, dir, out) && ok;
  out << "\nmore: plinth info MODEL [--json], plinth cluster MODEL [--json F] [--render PNG],\n"
      << "      plinth place --object O --env E --click X,Y,Z [--json F] [--export F.glb]\n"
      << "                   [--validate] [--robot URDF --base X,Y,Z [--reach-map auto]],\n"
      << "      plinth validate --object O... --env E... [--clicks N],\n"
      << "      plinth reach-map --robot URDF [--check N],\n"
      << "      plinth sweep --objects O... --envs E... --clicks grid:M --db F, plinth export F "
         "--csv,\n"
      << "      plinth heatmap --object O --env E --png F [--level Z], plinth report F --out D,\n"
      << "      plinth models, plinth --help\n";
  return ok ? 0 : 1;
}

}  // namespace plinth
