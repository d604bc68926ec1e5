// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/result_store.h"

#include <sqlite3.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <ostream>

#include "engine/error.h"

namespace plinth {
namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS sweep (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS models (
  role TEXT NOT NULL, id INTEGER NOT NULL, source TEXT NOT NULL, class TEXT, triangles INTEGER,
  clusters INTEGER, load_s REAL, cluster_s REAL, cache TEXT, repairs TEXT, error TEXT,
  PRIMARY KEY (role, id));
CREATE TABLE IF NOT EXISTS jobs (
  id INTEGER PRIMARY KEY, object INTEGER NOT NULL, env INTEGER NOT NULL, click INTEGER NOT NULL,
  click_x REAL, click_y REAL, click_z REAL, placements INTEGER,
  kind TEXT, contact TEXT, object_cluster INTEGER, hull_facet INTEGER, env_cluster INTEGER,
  x REAL, y REAL, z REAL, qx REAL, qy REAL, qz REAL, qw REAL,
  margin REAL, clearance REAL, click_distance REAL, at_click INTEGER, yaw_deg REAL,
  reach INTEGER,
  rejected_convexity INTEGER, rejected_inclusion INTEGER, rejected_stability INTEGER,
  rejected_reach INTEGER, rejected_collision INTEGER,
  candidates INTEGER, evaluated INTEGER, time_s REAL, error TEXT);
)sql";

// a prepared statement, finalized on scope exit
struct Statement {
  sqlite3_stmt* s = nullptr;
  Statement(sqlite3* db, const char* sql, const std::filesystem::path& path) {
    if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK) {
      throw InputError(path.string(),
                       std::string("not a plinth result store: ") + sqlite3_errmsg(db));
    }
  }
  ~Statement() { sqlite3_finalize(s); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
};

// bind a real, NULL when it is not finite (JSON and SQL have no infinity)
void bind_real(sqlite3_stmt* s, int k, double v) {
  if (std::isfinite(v)) {
    sqlite3_bind_double(s, k, v);
  } else {
    sqlite3_bind_null(s, k);
  }
}

// a text column, "" for NULL
std::string column_text(sqlite3_stmt* s, int c) {
  const unsigned char* t = sqlite3_column_text(s, c);
  return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
}

void bind_text(sqlite3_stmt* s, int k, const std::string& v) {
  sqlite3_bind_text(s, k, v.c_str(), int(v.size()), SQLITE_TRANSIENT);
}

// the last error: SQLite's message and, when a system call failed, the system's reason (a full
// disk, a file size limit, a read-only folder)
std::string store_error(sqlite3* db, const char* message = nullptr) {
  std::string why = message ? message : sqlite3_errmsg(db);
  const int code = sqlite3_errcode(db) & 0xff;
  if (const int e = sqlite3_system_errno(db); e != 0 && code != SQLITE_BUSY) {
    why += std::string(" (") + std::strerror(e) + ")";
  }
  return why;
}

// undo an open transaction; its own failure must not hide the error that led here
void rollback(sqlite3* db) { sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr); }

}  // namespace

ResultStore::ResultStore(const std::filesystem::path& path) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string why = db_ ? store_error(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InputError(path.string(), "cannot open the result store: " + why);
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    // WAL: a commit is one append, and a killed writer leaves every committed batch
    exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
    exec(kSchema);
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

ResultStore::~ResultStore() { sqlite3_close(db_); }

void ResultStore::exec(const std::string& sql) const {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string why = store_error(db_, message);
    sqlite3_free(message);
    throw InputError(path_.string(), "result store: " + why);
  }
}

std::string ResultStore::value(const std::string& key) const {
  Statement q(db_, "SELECT value FROM sweep WHERE key = ?1", path_);
  bind_text(q.s, 1, key);
  return sqlite3_step(q.s) == SQLITE_ROW
             ? std::string(reinterpret_cast<const char*>(sqlite3_column_text(q.s, 0)))
             : std::string();
}

void ResultStore::bind(const std::string& fingerprint, int64_t jobs, const std::string& shard) {
  // the recorded sweep, if any, and the recorded shard
  const std::string stored = value("fingerprint");
  if (!stored.empty()) {
    if (stored != fingerprint) {
      throw InputError(path_.string(),
                       "the result store holds another sweep (other models, clicks or options); "
                       "use another --db file");
    }
    const std::string held = value("shard");
    if (held != shard) {
      const auto name = [](const std::string& k) {
        return k.empty() ? std::string("the whole sweep") : "shard " + k;
      };
      throw InputError(path_.string(),
                       "the result store holds " + name(held) + ", not " + name(shard));
    }
    return;
  }
  // else this one
  exec("BEGIN");
  Statement put(db_, "INSERT INTO sweep (key, value) VALUES (?1, ?2)", path_);
  for (const auto& [key, text] : {std::pair<std::string, std::string>{"fingerprint", fingerprint},
                                  {"jobs", std::to_string(jobs)},
                                  {"shard", shard}}) {
    sqlite3_reset(put.s);
    bind_text(put.s, 1, key);
    bind_text(put.s, 2, text);
    if (sqlite3_step(put.s) != SQLITE_DONE) {
      const std::string why = store_error(db_);
      rollback(db_);
      throw InputError(path_.string(), "result store: " + why);
    }
  }
  exec("COMMIT");
}

std::vector<bool> ResultStore::done(int64_t jobs) const {
  std::vector<bool> d(size_t(std::max<int64_t>(jobs, 0)), false);
  Statement q(db_, "SELECT id FROM jobs", path_);
  while (sqlite3_step(q.s) == SQLITE_ROW) {
    const int64_t id = sqlite3_column_int64(q.s, 0);
    if (id >= 0 && id < jobs) {
      d[size_t(id)] = true;
    }
  }
  return d;
}

int64_t ResultStore::job_count() const {
  Statement q(db_, "SELECT COUNT(*) FROM jobs", path_);
  return sqlite3_step(q.s) == SQLITE_ROW ? sqlite3_column_int64(q.s, 0) : 0;
}

void ResultStore::put_models(const std::vector<ModelRow>& models) {
  exec("BEGIN");
  Statement put(db_,
                "INSERT OR REPLACE INTO models (id, role, source, triangles, clusters, load_s, "
                "cluster_s, cache, repairs, error, class) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, "
                "?9, ?10, ?11)",
                path_);
  for (const ModelRow& m : models) {
    sqlite3_reset(put.s);
    sqlite3_bind_int(put.s, 1, m.id);
    bind_text(put.s, 2, m.role);
    bind_text(put.s, 3, m.source);
    sqlite3_bind_int64(put.s, 4, m.triangles);
    sqlite3_bind_int64(put.s, 5, m.clusters);
    bind_real(put.s, 6, m.load_s);
    bind_real(put.s, 7, m.cluster_s);
    bind_text(put.s, 8, m.cache);
    bind_text(put.s, 9, m.repairs);
    if (m.error.empty()) {
      sqlite3_bind_null(put.s, 10);
    } else {
      bind_text(put.s, 10, m.error);
    }
    if (m.model_class.empty()) {
      sqlite3_bind_null(put.s, 11);
    } else {
      bind_text(put.s, 11, m.model_class);
    }
    if (sqlite3_step(put.s) != SQLITE_DONE) {
      const std::string why = store_error(db_);
      rollback(db_);
      throw InputError(path_.string(), "result store: " + why);
    }
  }
  exec("COMMIT");
}

void ResultStore::put_jobs(const std::vector<JobRow>& jobs) {
  exec("BEGIN");
  Statement put(db_,
                "INSERT OR IGNORE INTO jobs VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, "
                "?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25, ?26, ?27, "
                "?28, ?29, ?30, ?31, ?32, ?33, ?34, ?35)",
                path_);
  for (const JobRow& j : jobs) {
    sqlite3_stmt* s = put.s;
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
    sqlite3_bind_int64(s, 1, j.id);
    sqlite3_bind_int(s, 2, j.object);
    sqlite3_bind_int(s, 3, j.env);
    sqlite3_bind_int(s, 4, j.click);
    bind_real(s, 5, j.p_WClick.x());
    bind_real(s, 6, j.p_WClick.y());
    bind_real(s, 7, j.p_WClick.z());
    sqlite3_bind_int64(s, 8, j.placements);
    // the best placement (NULLs without one)
    if (j.has_best) {
      const Placement& p = j.best;
      const Eigen::Quaterniond q(p.X_WO.linear());
      bind_text(s, 9, placement_kind_name(p.kind));
      bind_text(s, 10, p.hull_facet >= 0 ? "hull_facet" : "cluster");
      sqlite3_bind_int(s, 11, p.object_cluster);
      sqlite3_bind_int(s, 12, p.hull_facet);
      sqlite3_bind_int(s, 13, p.env_cluster);
      const Eigen::Vector3d t = p.X_WO.translation();
      const double values[] = {t.x(), t.y(), t.z(),    q.x(),       q.y(),
                               q.z(), q.w(), p.margin, p.clearance, p.click_distance};
      for (int k = 0; k < 10; ++k) {
        bind_real(s, 14 + k, values[k]);
      }
      sqlite3_bind_int(s, 24, p.at_click ? 1 : 0);
      bind_real(s, 25, p.yaw * 180.0 / M_PI);
      if (p.q_reach.size() > 0) {
        sqlite3_bind_int(s, 26, 1);
      }
    }
    for (int t = 0; t < kPlacementTests; ++t) {
      sqlite3_bind_int64(s, 27 + t, j.rejected[size_t(t)]);
    }
    sqlite3_bind_int64(s, 32, j.candidates);
    sqlite3_bind_int64(s, 33, j.evaluated);
    bind_real(s, 34, j.time_s);
    if (!j.error.empty()) {
      bind_text(s, 35, j.error);
    }
    if (sqlite3_step(s) != SQLITE_DONE) {
      const std::string why = store_error(db_);
      rollback(db_);
      throw InputError(path_.string(), "result store: " + why);
    }
  }
  exec("COMMIT");
}

std::vector<JobRow> ResultStore::jobs() const {
  Statement q(db_, "SELECT * FROM jobs ORDER BY id", path_);
  const auto real = [&](int c) {
    return sqlite3_column_type(q.s, c) == SQLITE_NULL ? std::nan("")
                                                      : sqlite3_column_double(q.s, c);
  };
  const auto text = [&](int c) { return column_text(q.s, c); };
  std::vector<JobRow> out;
  int rc;
  while ((rc = sqlite3_step(q.s)) == SQLITE_ROW) {
    // the job and its click (columns in the schema's order)
    JobRow j;
    j.id = sqlite3_column_int64(q.s, 0);
    j.object = sqlite3_column_int(q.s, 1);
    j.env = sqlite3_column_int(q.s, 2);
    j.click = sqlite3_column_int(q.s, 3);
    j.p_WClick = {real(4), real(5), real(6)};
    j.placements = sqlite3_column_int64(q.s, 7);
    // the best placement, when there is one
    j.has_best = sqlite3_column_type(q.s, 8) != SQLITE_NULL;
    if (j.has_best) {
      Placement& p = j.best;
      p.kind = text(8) == "hang" ? PlacementKind::kHang : PlacementKind::kRest;
      p.object_cluster = sqlite3_column_int(q.s, 10);
      p.hull_facet = sqlite3_column_int(q.s, 11);
      p.env_cluster = sqlite3_column_int(q.s, 12);
      p.X_WO = Eigen::Isometry3d::Identity();
      p.X_WO.linear() =
          Eigen::Quaterniond(real(19), real(16), real(17), real(18)).toRotationMatrix();
      p.X_WO.translation() = Eigen::Vector3d(real(13), real(14), real(15));
      p.margin = real(20);
      p.clearance = real(21);
      p.click_distance = real(22);
      p.at_click = sqlite3_column_int(q.s, 23) != 0;
      p.yaw = real(24) * M_PI / 180.0;
    }
    // the counts, the time and the error
    for (int t = 0; t < kPlacementTests; ++t) {
      j.rejected[size_t(t)] = sqlite3_column_int64(q.s, 26 + t);
    }
    j.candidates = sqlite3_column_int64(q.s, 31);
    j.evaluated = sqlite3_column_int64(q.s, 32);
    j.time_s = real(33);
    j.error = text(34);
    out.push_back(std::move(j));
  }
  if (rc != SQLITE_DONE) {
    throw InputError(path_.string(), "result store: " + store_error(db_));
  }
  return out;
}

std::vector<ModelRow> ResultStore::models() const {
  Statement q(db_,
              "SELECT id, role, source, class, triangles, clusters, load_s, cluster_s, cache, "
              "repairs, error FROM models ORDER BY role DESC, id",
              path_);
  const auto text = [&](int c) { return column_text(q.s, c); };
  std::vector<ModelRow> out;
  int rc;
  while ((rc = sqlite3_step(q.s)) == SQLITE_ROW) {
    ModelRow m;
    m.id = sqlite3_column_int(q.s, 0);
    m.role = text(1);
    m.source = text(2);
    m.model_class = text(3);
    m.triangles = sqlite3_column_int64(q.s, 4);
    m.clusters = sqlite3_column_int64(q.s, 5);
    m.load_s = sqlite3_column_double(q.s, 6);
    m.cluster_s = sqlite3_column_double(q.s, 7);
    m.cache = text(8);
    m.repairs = text(9);
    m.error = text(10);
    out.push_back(std::move(m));
  }
  if (rc != SQLITE_DONE) {
    throw InputError(path_.string(), "result store: " + store_error(db_));
  }
  return out;
}

void ResultStore::put_value(const std::string& key, const std::string& text) {
  Statement put(db_, "INSERT OR REPLACE INTO sweep (key, value) VALUES (?1, ?2)", path_);
  bind_text(put.s, 1, key);
  bind_text(put.s, 2, text);
  if (sqlite3_step(put.s) != SQLITE_DONE) {
    throw InputError(path_.string(), "result store: " + store_error(db_));
  }
}

void remove_store(const std::filesystem::path& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm"}) {
    std::filesystem::remove(path.string() + suffix, ec);
  }
}

MergeSummary merge_stores(const std::filesystem::path& output,
                          const std::vector<std::filesystem::path>& inputs) {
  MergeSummary summary;
  ResultStore out(output);
  for (const std::filesystem::path& in : inputs) {
    // the input's sweep: the output's (or, for a new output, the first input's)
    std::error_code ec;
    if (!std::filesystem::is_regular_file(in, ec)) {
      throw InputError(in.string(), "no such result store");
    }
    std::string fingerprint, jobs;
    {
      const ResultStore source(in);
      fingerprint = source.value("fingerprint");
      jobs = source.value("jobs");
    }
    if (fingerprint.empty()) {
      throw InputError(in.string(), "the result store holds no sweep");
    }
    try {
      out.bind(fingerprint, std::stoll(jobs), "");
    } catch (const InputError& e) {
      throw InputError(in.string(), "cannot join " + output.string() + ": " + e.problem());
    }
    summary.jobs = std::stoll(jobs);
    // its rows, each once
    out.merge_from(in);
  }
  summary.rows = out.job_count();
  return summary;
}

void ResultStore::merge_from(const std::filesystem::path& in) {
  Statement attach(db_, "ATTACH DATABASE ?1 AS source", path_);
  bind_text(attach.s, 1, in.string());
  if (sqlite3_step(attach.s) != SQLITE_DONE) {
    throw InputError(in.string(), "cannot open the result store: " + store_error(db_));
  }
  try {
    exec(
        "BEGIN; INSERT OR IGNORE INTO jobs SELECT * FROM source.jobs; "
        "INSERT OR REPLACE INTO models SELECT * FROM source.models; "
        "INSERT OR IGNORE INTO sweep SELECT * FROM source.sweep; COMMIT;");
  } catch (...) {
    rollback(db_);
    sqlite3_exec(db_, "DETACH DATABASE source", nullptr, nullptr, nullptr);
    throw;
  }
  exec("DETACH DATABASE source");
}

void export_store(const std::filesystem::path& path, const std::string& table, bool jsonl,
                  std::ostream& out) {
  if (table != "jobs" && table != "models") {
    throw std::invalid_argument("a store has the tables jobs and models, not " + table);
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path.string(), "no such result store");
  }
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    throw InputError(path.string(), "cannot open the result store");
  }
  struct Closer {
    sqlite3* db;
    ~Closer() { sqlite3_close(db); }
  } closer{db};
  // (objects before environments, each by id)
  const std::string sql =
      "SELECT * FROM " + table + (table == "jobs" ? " ORDER BY id" : " ORDER BY role DESC, id");
  Statement q(db, sql.c_str(), path);
  const int columns = sqlite3_column_count(q.s);
  // CSV: a header, then the rows, text quoted where it must be
  const auto csv_text = [](const std::string& v) {
    if (v.find_first_of(",\"\n\r") == std::string::npos) {
      return v;
    }
    std::string quoted = "\"";
    for (char c : v) {
      quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    }
    return quoted + "\"";
  };
  if (!jsonl) {
    for (int c = 0; c < columns; ++c) {
      out << (c ? "," : "") << sqlite3_column_name(q.s, c);
    }
    out << "\n";
  }
  int rc;
  while ((rc = sqlite3_step(q.s)) == SQLITE_ROW) {
    nlohmann::json row = nlohmann::json::object();
    for (int c = 0; c < columns; ++c) {
      const int type = sqlite3_column_type(q.s, c);
      const char* name = sqlite3_column_name(q.s, c);
      if (jsonl) {
        row[name] =
            type == SQLITE_NULL      ? nlohmann::json()
            : type == SQLITE_INTEGER ? nlohmann::json(sqlite3_column_int64(q.s, c))
            : type == SQLITE_FLOAT
                ? nlohmann::json(sqlite3_column_double(q.s, c))
                : nlohmann::json(reinterpret_cast<const char*>(sqlite3_column_text(q.s, c)));
        continue;
      }
      out << (c ? "," : "");
      if (type == SQLITE_FLOAT) {
        char number[32];
        std::snprintf(number, sizeof number, "%.17g", sqlite3_column_double(q.s, c));
        out << number;
      } else if (type != SQLITE_NULL) {
        out << csv_text(reinterpret_cast<const char*>(sqlite3_column_text(q.s, c)));
      }
    }
    if (jsonl) {
      out << row.dump() << "\n";
    } else {
      out << "\n";
    }
  }
  if (rc != SQLITE_DONE) {
    throw InputError(path.string(), "result store: " + store_error(db));
  }
}

}  // namespace plinth
