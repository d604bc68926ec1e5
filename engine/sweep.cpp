// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/sweep.h"

#include <glob.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>

#include "engine/cache_entry.h"
#include "engine/cluster_cache.h"
#include "engine/error.h"
#include "engine/file_bytes.h"
#include "engine/model_summary.h"
#include "engine/psb_classes.h"
#include "kernels/parallel_for.h"

namespace plinth {
namespace {

constexpr const char* kModelExtensions[] = {".off",  ".ply", ".obj", ".stl", ".glb",
                                            ".gltf", ".dae", ".fbx", ".3ds"};

bool is_model_file(const std::filesystem::path& p) {
  const std::string e = lower_extension(p.string());
  return std::find(std::begin(kModelExtensions), std::end(kModelExtensions), e) !=
         std::end(kModelExtensions);
}

// a folder's model files, recursively, sorted
std::vector<std::string> folder_models(const std::string& folder) {
  std::vector<std::string> found;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(folder, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    std::error_code type_ec;
    if (it->is_regular_file(type_ec) && is_model_file(it->path())) {
      found.push_back(it->path().string());
    }
  }
  if (ec) {
    throw InputError(folder, "cannot list the folder: " + ec.message());
  }
  if (found.empty()) {
    throw InputError(folder, "holds no model files");
  }
  std::sort(found.begin(), found.end());
  return found;
}

// what a job is: an object, an environment, a click of it
struct JobRef {
  int32_t object, env, click;
};

// a hash as 16 hex digits
std::string hex16(uint64_t h) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// a mesh's hash as 16 hex digits: positions and indices
std::string mesh_hash_hex(const Mesh& mesh) {
  Fnv f;
  f.add(uint64_t(mesh.V.rows()));
  f.add(mesh.V.data(), size_t(mesh.V.size()) * sizeof(double));
  f.add(mesh.F.data(), size_t(mesh.F.size()) * sizeof(int32_t));
  return hex16(f.h);
}

// the fingerprint of a sweep: its models' sources, its environments' meshes (their clicks
// number the jobs), its clicks and options; the objects' meshes are checked one by one
// (check_object_meshes), so that a sweep resumes past an object that no longer loads
std::string fingerprint(const SweepSpec& spec,
                        const std::vector<std::shared_ptr<const PlacementModel>>& models,
                        const std::vector<std::vector<Eigen::Vector3d>>& clicks) {
  Fnv f;
  const auto add_text = [&](const std::string& s) {
    f.add(uint64_t(s.size()));
    f.add(s.data(), s.size());
  };
  add_text("plinth sweep 3");
  // the clustering's version: clusters of another version give other placements
  f.add(kPlanarClustersVersion);
  for (const auto* list : {&spec.objects, &spec.envs}) {
    f.add(uint64_t(list->size()));
    for (const SweepModel& m : *list) {
      // the source, the parts' sources and poses (the mesh below holds the rest), the contacts
      // and the grasp
      add_text(m.source);
      f.add(uint64_t(m.parts.size()));
      for (const ScenePart& part : m.parts) {
        add_text(part.source);
        f.add(part.X_WP.matrix().data(), 16 * sizeof(double));
        f.add(part.scale);
      }
      f.add(uint64_t(m.contact_points_O.size()));
      for (const Eigen::Vector3d& p : m.contact_points_O) {
        f.add(p.data(), 3 * sizeof(double));
      }
      f.add(uint8_t(m.X_OT.has_value()));
      if (m.X_OT) {
        f.add(m.X_OT->matrix().data(), 16 * sizeof(double));
      }
      add_text(m.clicks ? click_set_text(*m.clicks) : "");
    }
  }
  for (size_t k = spec.objects.size(); k < models.size(); ++k) {
    add_text(models[k] ? mesh_hash_hex(models[k]->model().mesh) : "");
  }
  add_text(click_set_text(spec.clicks));
  for (const auto& list : clicks) {
    f.add(uint64_t(list.size()));
    for (const Eigen::Vector3d& p : list) {
      f.add(p.data(), 3 * sizeof(double));
    }
  }
  const PlacementOptions& o = spec.place;
  for (double v : {o.gravity_W.x(), o.gravity_W.y(), o.gravity_W.z(), o.click_radius,
                   o.click_tolerance, o.friction, o.lift_margin, o.inclusion_tolerance,
                   o.min_margin, o.min_tip_angle, o.max_settle_tilt, o.contact_tolerance}) {
    f.add(v);
  }
  for (int v : {o.yaw_steps, int(o.all), int(o.full_support), int(o.clearance),
                int(o.reach.has_value()), int(o.click_only)}) {
    f.add(v);
  }
  f.add(uint64_t(o.contact_points_O.size()));
  for (const Eigen::Vector3d& p : o.contact_points_O) {
    f.add(p.data(), 3 * sizeof(double));
  }
  // the robot: its chain, base, grasp, lift and whether a map answers
  if (o.reach) {
    const ReachOptions& r = *o.reach;
    for (const ArmJoint& joint : r.arm->chain().joints) {
      f.add(uint8_t(joint.type));
      f.add(joint.X_PJ.matrix().data(), 16 * sizeof(double));
      f.add(joint.axis.data(), 3 * sizeof(double));
      f.add(joint.lower);
      f.add(joint.upper);
    }
    f.add(r.X_WB.matrix().data(), 16 * sizeof(double));
    f.add(uint8_t(r.X_OT.has_value()));
    if (r.X_OT) {
      f.add(r.X_OT->matrix().data(), 16 * sizeof(double));
    }
    f.add(r.preplace_lift);
    f.add(uint8_t(r.map != nullptr));
  }
  return hex16(f.h);
}

// before a store holding this sweep is bound again: an environment that loaded when its jobs
// ran must load now, for its clicks number the jobs
void check_envs_load(const ResultStore& store, const SweepSpec& spec,
                     const std::vector<ModelRow>& rows) {
  if (store.value("fingerprint").empty()) {
    return;
  }
  const size_t n_objects = spec.objects.size();
  for (const ModelRow& stored : store.models()) {
    const size_t e = n_objects + size_t(stored.id);
    if (stored.role == "env" && stored.error.empty() && stored.id >= 0 && e < rows.size() &&
        !rows[e].error.empty() && stored.source == rows[e].source) {
      throw InputError(store.path().string(),
                       "environment " + std::to_string(stored.id) + " (" + stored.source +
                           ") loaded when the store's jobs ran but not now: " + rows[e].error +
                           "; its clicks number the jobs, so the sweep resumes only with it "
                           "(restore it, or use another --db file)");
    }
  }
}

// the objects' meshes against those the store's jobs ran with (its "object_meshes"): the same,
// or gone (a file deleted or unreadable since: its committed jobs stay, its pending ones fail
// with its error, and its row keeps what was measured) pass; a changed or a newly loading
// object is another sweep. A store without them records this run's.
void check_object_meshes(ResultStore& store, const SweepSpec& spec,
                         const std::vector<std::shared_ptr<const PlacementModel>>& models,
                         std::vector<ModelRow>& rows) {
  const size_t n_objects = spec.objects.size();
  nlohmann::json now = nlohmann::json::array();
  for (size_t o = 0; o < n_objects; ++o) {
    now.push_back(models[o] ? mesh_hash_hex(models[o]->model().mesh) : "");
  }
  const std::string stored_text = store.value("object_meshes");
  if (stored_text.empty()) {
    store.put_value("object_meshes", now.dump());
    return;
  }
  const nlohmann::json before = nlohmann::json::parse(stored_text, nullptr, false);
  if (!before.is_array() || before.size() != n_objects) {
    throw InputError(store.path().string(),
                     "the result store's object_meshes are damaged; use another --db file");
  }
  std::vector<ModelRow> stored_rows;
  for (size_t o = 0; o < n_objects; ++o) {
    const std::string was = before[o].is_string() ? before[o].get<std::string>() : "?";
    if (was == now[o].get<std::string>()) {
      continue;
    }
    if (!was.empty() && was != "?" && !models[o]) {
      // gone since: the row keeps what was measured, with why it did not load now
      if (stored_rows.empty()) {
        stored_rows = store.models();
      }
      for (const ModelRow& r : stored_rows) {
        if (r.role == "object" && r.id == int32_t(o)) {
          const std::string error = rows[o].error;
          rows[o] = r;
          rows[o].error = error;
        }
      }
      continue;
    }
    throw InputError(store.path().string(),
                     "object " + std::to_string(o) + " (" + spec.objects[o].source + ") " +
                         (was.empty() ? "loads now but did not when the store's jobs ran"
                                      : "has changed since the store's jobs ran") +
                         "; use another --db file");
  }
}

// run one job
JobRow run_job(int64_t id, const JobRef& ref, const SweepSpec& spec,
               const std::vector<std::shared_ptr<const PlacementModel>>& models,
               const std::vector<ModelRow>& rows,
               const std::vector<std::vector<Eigen::Vector3d>>& clicks,
               const std::vector<PlacementOptions>& object_place, PlacementMemo* memo) {
  JobRow row;
  row.id = id;
  row.object = ref.object;
  row.env = ref.env;
  row.click = ref.click;
  const size_t o = size_t(ref.object), e = spec.objects.size() + size_t(ref.env);
  if (ref.click >= 0) {
    row.p_WClick = clicks[size_t(ref.env)][size_t(ref.click)];
  }
  // a model that failed, or an environment without clicks, fails the job
  if (!models[o]) {
    row.error = "the object did not load: " + rows[o].error;
    return row;
  }
  if (!models[e]) {
    row.error = "the environment did not load: " + rows[e].error;
    return row;
  }
  if (ref.click < 0) {
    row.error = "the environment has no clicks: no face faces up within the maximum slope";
    return row;
  }
  try {
    const PlacementResult r =
        place(*models[o], *models[e], row.p_WClick, object_place[size_t(ref.object)], memo);
    row.placements = int64_t(r.placements.size());
    row.has_best = !r.placements.empty();
    if (row.has_best) {
      row.best = r.placements.front();
    }
    row.rejected = r.rejected;
    row.candidates = r.candidates;
    row.evaluated = r.evaluated;
    row.time_s = r.time_s;
  } catch (const std::exception& error) {
    row.error = error.what();
  }
  return row;
}

// a pose as its 16 numbers (column-major), and back
nlohmann::json pose_json(const Eigen::Isometry3d& X) {
  return std::vector<double>(X.matrix().data(), X.matrix().data() + 16);
}

Eigen::Isometry3d pose_from_json(const nlohmann::json& j) {
  const auto numbers = j.get<std::vector<double>>();
  if (numbers.size() != 16) {
    throw std::invalid_argument("a pose is 16 numbers, not " + std::to_string(numbers.size()));
  }
  Eigen::Isometry3d X;
  std::copy(numbers.begin(), numbers.end(), X.matrix().data());
  return X;
}

}  // namespace

nlohmann::json sweep_model_json(const SweepModel& m) {
  const LoadOptions& o = m.load;
  nlohmann::json j = {{"source", m.source},
                      {"load",
                       {{"parts", o.parts == PartMode::kKeep ? "keep" : "merge"},
                        {"weld_tolerance", o.weld_tolerance},
                        {"scale", o.scale},
                        {"longest_side", o.longest_side},
                        {"strict", o.strict},
                        {"max_edge", o.grid.max_edge},
                        {"max_depth_jump", o.grid.max_depth_jump}}}};
  nlohmann::json parts = nlohmann::json::array();
  for (const ScenePart& part : m.parts) {
    parts.push_back(
        {{"source", part.source}, {"pose", pose_json(part.X_WP)}, {"scale", part.scale}});
  }
  j["parts"] = parts;
  nlohmann::json contacts = nlohmann::json::array();
  for (const Eigen::Vector3d& p : m.contact_points_O) {
    contacts.push_back({p.x(), p.y(), p.z()});
  }
  j["contacts"] = contacts;
  j["grasp"] = m.X_OT ? pose_json(*m.X_OT) : nlohmann::json();
  j["clicks"] = m.clicks ? click_set_json(*m.clicks) : nlohmann::json();
  return j;
}

SweepModel sweep_model_from_json(const nlohmann::json& j) {
  try {
    SweepModel m;
    m.source = j.at("source").get<std::string>();
    const nlohmann::json& o = j.at("load");
    m.load.parts = o.at("parts").get<std::string>() == "keep" ? PartMode::kKeep : PartMode::kMerge;
    m.load.weld_tolerance = o.at("weld_tolerance").get<double>();
    m.load.scale = o.at("scale").get<double>();
    m.load.longest_side = o.at("longest_side").get<double>();
    m.load.strict = o.at("strict").get<bool>();
    m.load.grid.max_edge = o.at("max_edge").get<double>();
    m.load.grid.max_depth_jump = o.at("max_depth_jump").get<double>();
    for (const nlohmann::json& part : j.at("parts")) {
      m.parts.push_back({part.at("source").get<std::string>(), pose_from_json(part.at("pose")),
                         part.at("scale").get<double>()});
    }
    for (const nlohmann::json& p : j.at("contacts")) {
      const auto xyz = p.get<std::vector<double>>();
      if (xyz.size() != 3) {
        throw std::invalid_argument("a contact point is 3 numbers");
      }
      m.contact_points_O.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
    if (!j.at("grasp").is_null()) {
      m.X_OT = pose_from_json(j.at("grasp"));
    }
    if (!j.at("clicks").is_null()) {
      m.clicks = click_set_from_json(j.at("clicks"));
    }
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("a sweep model's description is malformed: ") +
                                e.what());
  }
}

std::shared_ptr<const PlacementModel> load_sweep_model(const SweepModel& model,
                                                       const std::filesystem::path& cache_dir) {
  if (model.prepared) {
    return model.prepared;
  }
  if (!model.parts.empty()) {
    return prepare_placement_model(load_scene(model.parts, model.source, model.load), cache_dir);
  }
  return load_placement_model(model.source, model.load, cache_dir);
}

std::vector<SweepModel> sweep_models(const std::vector<std::string>& sources,
                                     const LoadOptions& load) {
  std::vector<SweepModel> out;
  for (const std::string& source : sources) {
    SweepModel m;
    m.source = source;
    m.load = load;
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<std::string> expand_model_paths(const std::vector<std::string>& paths,
                                            bool folders_are_scenes) {
  std::vector<std::string> out;
  const auto add = [&](const std::string& p) {
    std::error_code ec;
    if (!folders_are_scenes && std::filesystem::is_directory(p, ec)) {
      for (std::string& f : folder_models(p)) {
        out.push_back(std::move(f));
      }
    } else {
      out.push_back(p);
    }
  };
  for (const std::string& p : paths) {
    if (p.rfind("gen:", 0) == 0 || p.find_first_of("*?[") == std::string::npos) {
      add(p);
      continue;
    }
    // a glob: its matches, sorted
    glob_t g{};
    const int rc = ::glob(p.c_str(), 0, nullptr, &g);
    std::vector<std::string> matches(g.gl_pathv, g.gl_pathv + (rc == 0 ? g.gl_pathc : 0));
    globfree(&g);
    if (matches.empty()) {
      throw InputError(p, "the pattern matches no file");
    }
    for (const std::string& m : matches) {
      add(m);
    }
  }
  return out;
}

SweepSummary run_sweep(const SweepSpec& spec, ResultStore& store,
                       const std::function<void(const SweepProgress&)>& progress,
                       const std::atomic<bool>* stop) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (spec.batch < 1) {
    throw std::invalid_argument("a sweep's batch must hold at least one job");
  }
  if (spec.shards < 1 || spec.shard < 0 || spec.shard >= spec.shards) {
    throw std::invalid_argument("a sweep's shard must be K/N with 1 <= K <= N");
  }
  SweepSummary summary;

  // the models, each loaded and clustered once; a failure is its row's error. The environments
  // start first: they are the largest models as a rule, and one started last held up the
  // loading while the other threads had nothing left to load
  const size_t n_objects = spec.objects.size(), n = n_objects + spec.envs.size();
  std::vector<std::shared_ptr<const PlacementModel>> models(n);
  std::vector<ModelRow> rows(n);
  parallel_for(size_t(0), n, [&](size_t k) {
    const size_t i = k < spec.envs.size() ? n_objects + k : k - spec.envs.size();
    if (stop != nullptr && stop->load()) {
      return;  // asked to stop: no more models load
    }
    ModelRow& row = rows[i];
    const bool object = i < n_objects;
    row.id = int32_t(object ? i : i - n_objects);
    row.role = object ? "object" : "env";
    const SweepModel& source = object ? spec.objects[i] : spec.envs[i - n_objects];
    row.source = source.source;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      row.model_class = source.parts.empty() ? psb_class(source.source) : "";
      models[i] = load_sweep_model(source, spec.cache_dir);
      const PlacementModel& m = *models[i];
      row.triangles = m.model().mesh.F.rows();
      row.clusters = int64_t(m.clusters().clusters.size());
      row.cluster_s = m.clusters().time_s;
      row.load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() -
                   row.cluster_s;
      row.cache = cache_result_name(m.clusters().cache);
      row.repairs = model_json(m.model())["repairs"].dump();
    } catch (const std::exception& error) {
      models[i].reset();
      row.error = error.what();
    }
  });
  // asked to stop while the models loaded: nothing is written, no job counted (a rerun starts
  // the sweep afresh)
  if (stop != nullptr && stop->load()) {
    summary.stopped = true;
    return summary;
  }
  summary.models = int64_t(n);
  for (const ModelRow& row : rows) {
    summary.failed_models += row.error.empty() ? 0 : 1;
  }

  // each object's query options: the sweep's, with its own contacts and grasp
  std::vector<PlacementOptions> object_place(n_objects, spec.place);
  for (size_t o = 0; o < n_objects; ++o) {
    const SweepModel& m = spec.objects[o];
    if (!m.contact_points_O.empty()) {
      object_place[o].contact_points_O = m.contact_points_O;
    }
    if (m.X_OT && object_place[o].reach) {
      object_place[o].reach->X_OT = m.X_OT;
    }
  }

  // the clicks of each environment, and the jobs in their fixed order
  std::vector<std::vector<Eigen::Vector3d>> clicks(spec.envs.size());
  parallel_for(size_t(0), spec.envs.size(), [&](size_t e) {
    if (models[n_objects + e]) {
      const ClickSet& set = spec.envs[e].clicks ? *spec.envs[e].clicks : spec.clicks;
      clicks[e] = clicks_for(*models[n_objects + e], set, spec.place.gravity_W, int(e));
    }
  });
  std::vector<JobRef> jobs;
  for (size_t e = 0; e < spec.envs.size(); ++e) {
    const int32_t n_clicks = std::max<int32_t>(1, int32_t(clicks[e].size()));
    for (int32_t c = 0; c < n_clicks; ++c) {
      for (size_t o = 0; o < n_objects; ++o) {
        jobs.push_back({int32_t(o), int32_t(e), clicks[e].empty() ? -1 : c});
      }
    }
  }
  summary.sweep_jobs = int64_t(jobs.size());

  // the store: this sweep's (this shard's), with what earlier runs committed
  const std::string shard =
      spec.shards > 1 ? std::to_string(spec.shard + 1) + "/" + std::to_string(spec.shards) : "";
  check_envs_load(store, spec, rows);
  store.bind(fingerprint(spec, models, clicks), summary.sweep_jobs, shard);
  check_object_meshes(store, spec, models, rows);
  store.put_models(rows);
  // and how to see it again: the models as they load, the clicks, gravity, the switches
  nlohmann::json described = {
      {"objects", nlohmann::json::array()},
      {"envs", nlohmann::json::array()},
      {"clicks", click_set_json(spec.clicks)},
      {"gravity", {spec.place.gravity_W.x(), spec.place.gravity_W.y(), spec.place.gravity_W.z()}},
      {"yaw_steps", spec.place.yaw_steps},
      {"all", spec.place.all},
      {"full_support", spec.place.full_support},
      {"click_only", spec.place.click_only},
      {"robot", spec.place.reach.has_value()}};
  for (const SweepModel& m : spec.objects) {
    described["objects"].push_back(sweep_model_json(m));
  }
  for (const SweepModel& m : spec.envs) {
    described["envs"].push_back(sweep_model_json(m));
  }
  store.put_value("spec", described.dump());
  const std::vector<bool> done = store.done(summary.sweep_jobs);
  std::vector<int64_t> pending;
  for (int64_t id = spec.shard; id < summary.sweep_jobs; id += spec.shards) {
    ++summary.jobs;
    if (!done[size_t(id)]) {
      pending.push_back(id);
    }
  }
  summary.skipped = summary.jobs - int64_t(pending.size());
  SweepProgress at{summary.skipped, summary.jobs, summary.skipped, elapsed()};
  if (progress) {
    progress(at);
  }

  // the rest on the pool, each job started as a thread frees up (no batch waits for its slowest
  // job); finished rows gather and are committed `batch` at a time, one transaction each, by the
  // thread that fills the batch while the others go on running jobs
  // (each object on each environment keeps the outcomes of its click-independent candidates)
  std::vector<std::unique_ptr<PlacementMemo>> memos(spec.envs.size() * n_objects);
  for (auto& m : memos) {
    m = std::make_unique<PlacementMemo>();
  }
  std::mutex gather_mutex, commit_mutex;
  std::vector<JobRow> gathered;
  const auto commit = [&](std::vector<JobRow> done_rows) {
    const std::lock_guard<std::mutex> lock(commit_mutex);
    store.put_jobs(done_rows);
    for (const JobRow& row : done_rows) {
      summary.failed += row.error.empty() ? 0 : 1;
      summary.found += row.has_best ? 1 : 0;
    }
    summary.ran += int64_t(done_rows.size());
    at.done += int64_t(done_rows.size());
    at.elapsed_s = elapsed();
    if (progress) {
      progress(at);
    }
  };
  // the environments' collision trees come first, on the pool beside the first jobs: each takes
  // one thread a while (about 90 ms for a 27k-triangle shelf), and every job on its environment
  // needs it
  const size_t warm = pending.empty() ? 0 : spec.envs.size();
  parallel_for_ranges(
      size_t(0), warm + pending.size(), size_t(1), [&](const IndexRange<size_t>& range) {
        for (size_t k = range.begin(); k != range.end(); ++k) {
          // (asked to stop: no job starts)
          if (stop != nullptr && stop->load()) {
            return;
          }
          if (k < warm) {
            // (a tree that cannot be made fails each of its environment's jobs, in their rows)
            try {
              if (models[n_objects + k]) {
                models[n_objects + k]->collision();
              }
            } catch (const std::exception&) {
            }
            continue;
          }
          const int64_t id = pending[k - warm];
          const JobRef& ref = jobs[size_t(id)];
          PlacementMemo* memo = memos[size_t(ref.env) * n_objects + size_t(ref.object)].get();
          JobRow row = run_job(id, ref, spec, models, rows, clicks, object_place, memo);
          std::vector<JobRow> full;
          {
            const std::lock_guard<std::mutex> lock(gather_mutex);
            gathered.push_back(std::move(row));
            if (gathered.size() >= size_t(spec.batch)) {
              full.swap(gathered);
            }
          }
          if (!full.empty()) {
            commit(std::move(full));
          }
        }
      });
  if (!gathered.empty()) {
    commit(std::move(gathered));
  }
  summary.stopped = summary.skipped + summary.ran < summary.jobs;
  summary.time_s = elapsed();
  return summary;
}

}  // namespace plinth
