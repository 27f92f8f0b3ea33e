// The SQLite result store. The schema's version is SQLite's user_version; each migration takes
// the database one version further, in a transaction.
#include <sqlite3.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>

#include "joined_list.hpp"
#include "ldvrig/rig/files/utf8.hpp"
#include "ldvrig/rig/records/result_store.hpp"

namespace ldvrig::rig {

namespace {

constexpr std::array<const char*, 6> kMigrations{
    // 1: runs, phases, measurements.
    "CREATE TABLE runs (id TEXT PRIMARY KEY, kind TEXT NOT NULL, dut_serial TEXT NOT NULL, station_id TEXT NOT NULL,"
    " operator TEXT NOT NULL, started TEXT NOT NULL, ended TEXT, outcome TEXT, software TEXT NOT NULL, record_path TEXT);"
    "CREATE TABLE phases (run_id TEXT NOT NULL REFERENCES runs(id), seq INTEGER NOT NULL, name TEXT NOT NULL,"
    " outcome TEXT NOT NULL, started TEXT NOT NULL, ended TEXT NOT NULL, error TEXT, PRIMARY KEY (run_id, seq));"
    "CREATE TABLE measurements (run_id TEXT NOT NULL REFERENCES runs(id), phase TEXT NOT NULL, name TEXT NOT NULL,"
    " value REAL, unit TEXT NOT NULL, low REAL, high REAL, outcome TEXT NOT NULL);",
    // 2: the indexes that results list filters by.
    "CREATE INDEX runs_by_serial ON runs(dut_serial, started); CREATE INDEX runs_by_station ON runs(station_id, started);"
    "CREATE INDEX measurements_by_run ON measurements(run_id);",
    // 3: why a run ended as it did (ERROR: the disk filled, the LDV went away, ...).
    "ALTER TABLE runs ADD COLUMN ended_because TEXT;",
    // 4: the plan and limits a run used (for yield per plan and limits version); where each run was synced to.
    "ALTER TABLE runs ADD COLUMN plan TEXT; ALTER TABLE runs ADD COLUMN limits TEXT;"
    "CREATE TABLE sync_log (run_id TEXT NOT NULL REFERENCES runs(id), target TEXT NOT NULL, synced TEXT NOT NULL,"
    " PRIMARY KEY (run_id, target));",
    // 5: the plan's and the limits' hashes (stats group by them); whether the bench was simulated.
    // Before, a simulated run was known only by the station id that --sim and sim-bench gave it.
    "ALTER TABLE runs ADD COLUMN plan_sha256 TEXT; ALTER TABLE runs ADD COLUMN limits_sha256 TEXT;"
    "ALTER TABLE runs ADD COLUMN simulated INTEGER NOT NULL DEFAULT 0;"
    "UPDATE runs SET simulated = 1 WHERE station_id IN ('sim', 'sim-bench');",
    // 6: each run's attempt (RunInfo::attempt), the runs already there numbered in the order they
    // began (a run id is time-ordered: it breaks ties of one second).
    "ALTER TABLE runs ADD COLUMN attempt INTEGER;"
    "UPDATE runs SET attempt = 1 + (SELECT COUNT(*) FROM runs AS e WHERE e.dut_serial = runs.dut_serial AND e.kind = runs.kind"
    " AND (e.started < runs.started OR (e.started = runs.started AND e.id < runs.id)) AND (e.outcome IS NULL OR e.outcome <> 'ABORTED'));",
};

class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& where) : db_(db), where_(where) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, const std::string& s) {
    sqlite3_bind_text(stmt_, i, s.c_str(), -1, SQLITE_TRANSIENT);
    return *this;
  }
  Statement& bind(int i, const std::optional<double>& v) {
    v ? sqlite3_bind_double(stmt_, i, *v) : sqlite3_bind_null(stmt_, i);
    return *this;
  }
  Statement& bind(int i, int v) {
    sqlite3_bind_int(stmt_, i, v);
    return *this;
  }
  bool step() {
    const int r = sqlite3_step(stmt_);
    if (r == SQLITE_ROW) return true;
    if (r != SQLITE_DONE) fail("step");
    return false;
  }
  std::string text(int c) const {
    const auto* t = sqlite3_column_text(stmt_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  std::optional<double> real(int c) const {
    if (sqlite3_column_type(stmt_, c) == SQLITE_NULL) return std::nullopt;
    return sqlite3_column_double(stmt_, c);
  }

 private:
  [[noreturn]] void fail(const char* what) const { throw std::runtime_error(where_ + ": " + what + ": " + sqlite3_errmsg(db_)); }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string where_;
};

constexpr int kBusyTimeoutMs = 5000;  // how long a writer waits on a busy database

class SqliteResultStore : public ResultStore {
 public:
  explicit SqliteResultStore(const std::filesystem::path& file) : where_(file.string()) {
    if (sqlite3_open(file.c_str(), &db_) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw std::runtime_error(where_ + ": cannot open the results database: " + why);
    }
    sqlite3_busy_timeout(db_, kBusyTimeoutMs);
    try {
      enable_wal();
      exec("PRAGMA foreign_keys=ON;");
      migrate();
    } catch (...) {  // a constructor that throws runs no destructor: the connection is closed here
      sqlite3_close(db_);
      throw;
    }
  }
  ~SqliteResultStore() override { sqlite3_close(db_); }

  int next_attempt(const std::string& dut_serial, const std::string& kind) override {
    Statement s(db_, "SELECT 1 + COUNT(*) FROM runs WHERE dut_serial = ? AND kind = ? AND (outcome IS NULL OR outcome <> 'ABORTED')", where_);
    s.bind(1, dut_serial).bind(2, kind).step();
    return static_cast<int>(s.real(0).value_or(1.0));
  }

  void begin_run(const RunInfo& r) override {
    // No row that the store's own readers could not read: every text is UTF-8.
    for (const auto& [field, text] : {std::pair<const char*, const std::string&>{"id", r.id}, {"kind", r.kind},
                                      {"DUT serial", r.dut_serial}, {"station id", r.station_id},
                                      {"operator", r.operator_name}, {"record path", r.record_path}})
      if (!is_valid_utf8(text)) throw std::invalid_argument(where_ + ": the run's " + std::string(field) + " is not valid UTF-8");
    insert_run(r);
  }

  void add_phase(const std::string& run_id, const PhaseRecord& p) override {
    in_transaction([&] { insert_phase(run_id, p); });
  }

  void end_run(const std::string& run_id, TestOutcome outcome, const std::string& ended, const std::string& why) override {
    set_end(run_id, to_string(outcome), ended, why);
  }

  bool add_finished_run(const RunSummary& run, const std::vector<PhaseRecord>& phases) override {
    bool added = false;
    in_transaction([&] {
      Statement have(db_, "SELECT outcome FROM runs WHERE id = ?", where_);
      if (have.bind(1, run.info.id).step()) {
        if (have.text(0).empty()) throw std::runtime_error(where_ + ": holds run " + run.info.id + " unfinished: not overwritten");
        return;
      }
      insert_run(run.info);
      for (const PhaseRecord& p : phases) insert_phase(run.info.id, p);
      set_end(run.info.id, run.outcome, run.ended, run.ended_because);
      added = true;
    });
    return added;
  }

  void mark_synced(const std::string& run_id, const std::string& target) override {
    Statement s(db_, "INSERT OR IGNORE INTO sync_log (run_id, target, synced) VALUES (?, ?, strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))", where_);
    s.bind(1, run_id).bind(2, target).step();
  }

  std::vector<RunSummary> runs(const RunFilter& f) override {
    Statement s(db_,
                "SELECT id, kind, dut_serial, station_id, operator, started, software, record_path, ended, outcome, ended_because,"
                " plan, limits, (SELECT group_concat(target, char(31)) FROM sync_log WHERE run_id = id), plan_sha256, limits_sha256,"
                " simulated, attempt FROM runs"
                " WHERE (?1 IS NULL OR dut_serial = ?1) AND (?2 IS NULL OR station_id = ?2) AND (?3 IS NULL OR outcome = ?3)"
                " AND (?4 IS NULL OR kind = ?4) AND (?5 IS NULL OR started >= ?5) AND (?6 IS NULL OR started <= ?6)"
                " AND (?7 IS NULL OR simulated = ?7) ORDER BY started",
                where_);
    const auto bind = [&](int i, const std::optional<std::string>& v) {
      if (v) s.bind(i, *v);
    };
    bind(1, f.serial);
    bind(2, f.station);
    bind(3, f.outcome);
    bind(4, f.kind);
    bind(5, f.since);
    bind(6, f.until);
    if (f.simulated) s.bind(7, *f.simulated ? 1 : 0);
    std::vector<RunSummary> out;
    while (s.step()) {
      RunSummary r;
      r.info = {s.text(0),  s.text(1),  s.text(2),  s.text(3),  s.text(4),  s.text(5),         s.text(6),
                s.text(7),  s.text(11), s.text(12), s.text(14), s.text(15), s.text(16) == "1", static_cast<int>(s.real(17).value_or(0.0))};
      r.ended = s.text(8);
      r.outcome = s.text(9);
      r.ended_because = s.text(10);
      r.synced_to = split_joined(s.text(13));
      out.push_back(std::move(r));
    }
    return out;
  }

  std::vector<PhaseRecord> phases(const std::string& run_id) override {
    std::vector<PhaseRecord> out;
    Statement s(db_, "SELECT name, outcome, started, ended, error FROM phases WHERE run_id = ? ORDER BY seq", where_);
    s.bind(1, run_id);
    while (s.step()) out.push_back({s.text(0), phase_outcome_from(s.text(1)), s.text(2), s.text(3), s.text(4), {}});
    Statement m(db_, "SELECT phase, name, value, unit, low, high, outcome FROM measurements WHERE run_id = ? ORDER BY rowid", where_);
    m.bind(1, run_id);
    while (m.step())
      for (PhaseRecord& p : out)
        if (p.name == m.text(0)) p.measurements.push_back({m.text(1), m.text(3), m.text(0), m.real(2), m.real(4), m.real(5),
                                                           measurement_outcome_from(m.text(6))});
    return out;
  }

 private:
  void insert_run(const RunInfo& r) {
    Statement s(db_,
                "INSERT INTO runs (id, kind, dut_serial, station_id, operator, started, software, record_path, plan, limits,"
                " plan_sha256, limits_sha256, simulated, attempt) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                where_);
    s.bind(1, r.id).bind(2, r.kind).bind(3, r.dut_serial).bind(4, r.station_id).bind(5, r.operator_name).bind(6, r.started);
    s.bind(7, r.software).bind(8, r.record_path).bind(9, r.plan).bind(10, r.limits).bind(11, r.plan_sha256).bind(12, r.limits_sha256);
    s.bind(13, r.simulated ? 1 : 0);
    r.attempt > 0 ? s.bind(14, r.attempt) : s.bind(14, std::optional<double>());
    s.step();
  }

  // The next seq of the run's phases is read inside the caller's transaction.
  void insert_phase(const std::string& run_id, const PhaseRecord& p) {
    Statement count(db_, "SELECT COUNT(*) FROM phases WHERE run_id = ?", where_);
    count.bind(1, run_id).step();
    const int seq = static_cast<int>(count.real(0).value_or(0.0));
    Statement s(db_, "INSERT INTO phases (run_id, seq, name, outcome, started, ended, error) VALUES (?, ?, ?, ?, ?, ?, ?)", where_);
    s.bind(1, run_id).bind(2, seq).bind(3, p.name).bind(4, to_string(p.outcome)).bind(5, p.started).bind(6, p.ended);
    s.bind(7, p.error).step();
    for (const Measurement& m : p.measurements) {
      Statement ms(db_,
                   "INSERT INTO measurements (run_id, phase, name, value, unit, low, high, outcome) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                   where_);
      ms.bind(1, run_id).bind(2, p.name).bind(3, m.name).bind(4, m.value).bind(5, m.unit).bind(6, m.low).bind(7, m.high);
      ms.bind(8, to_string(m.outcome)).step();
    }
  }

  void set_end(const std::string& run_id, const std::string& outcome, const std::string& ended, const std::string& why) {
    Statement s(db_, "UPDATE runs SET ended = ?, outcome = ?, ended_because = ? WHERE id = ?", where_);
    s.bind(1, ended).bind(2, outcome);
    if (!why.empty()) s.bind(3, why);
    s.bind(4, run_id).step();
  }

  template <class Work>
  void in_transaction(Work&& work) {
    exec("BEGIN IMMEDIATE");
    try {
      work();
      exec("COMMIT");
    } catch (...) {
      roll_back();
      throw;
    }
  }

  // SQLite ends a transaction itself on some errors (a full disk among them): a ROLLBACK then would
  // fail with "no transaction is active" and hide the error that matters.
  void roll_back() noexcept {
    if (sqlite3_get_autocommit(db_) == 0) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }

  void exec(const char* sql) {
    char* error = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string why = error ? error : "unknown";
      sqlite3_free(error);
      throw std::runtime_error(where_ + ": " + why);
    }
  }

  // Switching a fresh database to WAL needs it alone for a moment, and SQLite answers BUSY at once
  // rather than through the busy handler: stations opening one fresh database together retry here,
  // each after a short random pause, until the busy timeout.
  void enable_wal() {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kBusyTimeoutMs);
    std::minstd_rand jitter(static_cast<unsigned>(reinterpret_cast<std::uintptr_t>(this)));
    for (;;) {
      sqlite3_stmt* st = nullptr;
      int rc = sqlite3_prepare_v2(db_, "PRAGMA journal_mode=WAL", -1, &st, nullptr);
      std::string mode;
      if (rc == SQLITE_OK) {
        rc = sqlite3_step(st);
        if (rc == SQLITE_ROW) mode = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
      }
      sqlite3_finalize(st);
      if (rc == SQLITE_ROW) {
        if (mode != "wal") throw std::runtime_error(where_ + ": the results database cannot use WAL (journal mode " + mode + ")");
        return;
      }
      if ((rc & 0xFF) != SQLITE_BUSY || std::chrono::steady_clock::now() > deadline)
        throw std::runtime_error(where_ + ": cannot open the results database: " + sqlite3_errmsg(db_));
      std::this_thread::sleep_for(std::chrono::milliseconds(2 + jitter() % 20));
    }
  }

  std::size_t schema_version() {
    Statement v(db_, "PRAGMA user_version", where_);
    v.step();
    const auto version = static_cast<std::size_t>(v.real(0).value_or(0.0));
    if (version > kMigrations.size())
      throw std::runtime_error(where_ + ": the results database has schema version " + std::to_string(version) +
                               ", newer than this ldvrig's " + std::to_string(kMigrations.size()) + ": update ldvrig");
    return version;
  }

  // The version is read again and raised under the write lock, so that stations opening one fresh
  // database at once migrate it once; a current database is only read.
  void migrate() {
    if (schema_version() == kMigrations.size()) return;
    in_transaction([&] {
      for (std::size_t i = schema_version(); i < kMigrations.size(); ++i) {
        exec(kMigrations[i]);
        exec(("PRAGMA user_version = " + std::to_string(i + 1)).c_str());
      }
    });
  }

  std::string where_;
  sqlite3* db_ = nullptr;
};

}  // namespace

std::unique_ptr<ResultStore> open_sqlite_store(const std::filesystem::path& file) { return std::make_unique<SqliteResultStore>(file); }

}  // namespace ldvrig::rig
