// The PostgreSQL result store, through libpq. The same schema ideas as SQLite's, made append-only:
// a run's end is a row of its own (run_ends) rather than an update of the run, so that a station's
// role needs INSERT and SELECT only; triggers refuse any UPDATE or DELETE and any phase added to a
// finished run. The schema's version is ldvrig_schema's; migrations run under an advisory lock.
#include <libpq-fe.h>

#include <array>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "joined_list.hpp"
#include "ldvrig/rig/files/utf8.hpp"
#include "ldvrig/rig/records/database_name.hpp"
#include "ldvrig/rig/records/result_store.hpp"

namespace ldvrig::rig {

namespace {

constexpr std::array<const char*, 3> kMigrations{
    // 1: runs, their ends, phases, measurements, the sync log; the roles of stations and readers.
    R"sql(
CREATE TABLE runs (id text PRIMARY KEY, kind text NOT NULL, dut_serial text NOT NULL, station_id text NOT NULL,
  operator text NOT NULL, started text NOT NULL, software text NOT NULL, record_path text, plan text, limits text,
  received timestamptz NOT NULL DEFAULT now());
CREATE TABLE run_ends (run_id text PRIMARY KEY REFERENCES runs(id), ended text NOT NULL, outcome text NOT NULL,
  ended_because text, received timestamptz NOT NULL DEFAULT now());
CREATE TABLE phases (run_id text NOT NULL REFERENCES runs(id), seq integer NOT NULL, name text NOT NULL,
  outcome text NOT NULL, started text NOT NULL, ended text NOT NULL, error text, PRIMARY KEY (run_id, seq));
CREATE TABLE measurements (run_id text NOT NULL, phase_seq integer NOT NULL, seq integer NOT NULL, name text NOT NULL,
  value double precision, unit text NOT NULL, low double precision, high double precision, outcome text NOT NULL,
  PRIMARY KEY (run_id, phase_seq, seq), FOREIGN KEY (run_id, phase_seq) REFERENCES phases(run_id, seq));
CREATE TABLE sync_log (run_id text NOT NULL REFERENCES runs(id), target text NOT NULL,
  synced timestamptz NOT NULL DEFAULT now(), PRIMARY KEY (run_id, target));
CREATE INDEX runs_by_serial ON runs(dut_serial, started);
CREATE INDEX runs_by_station ON runs(station_id, started);
CREATE FUNCTION ldvrig_refuse_change() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
  RAISE EXCEPTION 'results are append-only: % on % refused', TG_OP, TG_TABLE_NAME USING ERRCODE = 'insufficient_privilege';
END $$;
CREATE FUNCTION ldvrig_refuse_after_end() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
  IF EXISTS (SELECT 1 FROM run_ends WHERE run_id = NEW.run_id) THEN
    RAISE EXCEPTION 'run % is finished: nothing more is added to it', NEW.run_id USING ERRCODE = 'integrity_constraint_violation';
  END IF;
  RETURN NEW;
END $$;
CREATE TRIGGER runs_append_only BEFORE UPDATE OR DELETE ON runs FOR EACH ROW EXECUTE FUNCTION ldvrig_refuse_change();
CREATE TRIGGER run_ends_append_only BEFORE UPDATE OR DELETE ON run_ends FOR EACH ROW EXECUTE FUNCTION ldvrig_refuse_change();
CREATE TRIGGER phases_append_only BEFORE UPDATE OR DELETE ON phases FOR EACH ROW EXECUTE FUNCTION ldvrig_refuse_change();
CREATE TRIGGER measurements_append_only BEFORE UPDATE OR DELETE ON measurements FOR EACH ROW EXECUTE FUNCTION ldvrig_refuse_change();
CREATE TRIGGER phases_of_open_runs BEFORE INSERT ON phases FOR EACH ROW EXECUTE FUNCTION ldvrig_refuse_after_end();
CREATE TRIGGER measurements_of_open_runs BEFORE INSERT ON measurements FOR EACH ROW EXECUTE FUNCTION ldvrig_refuse_after_end();
DO $$ BEGIN CREATE ROLE ldvrig_station NOLOGIN; EXCEPTION WHEN duplicate_object OR unique_violation THEN NULL; END $$;
DO $$ BEGIN CREATE ROLE ldvrig_reader NOLOGIN; EXCEPTION WHEN duplicate_object OR unique_violation THEN NULL; END $$;
GRANT SELECT, INSERT ON runs, run_ends, phases, measurements, sync_log TO ldvrig_station;
GRANT SELECT ON runs, run_ends, phases, measurements, sync_log, ldvrig_schema TO ldvrig_station, ldvrig_reader;
)sql",
    // 2: the plan's and the limits' hashes (stats group by them); whether the bench was simulated.
    // Before, a simulated run was known only by the station id that --sim and sim-bench gave it:
    // the one change of existing rows, made by the migration with the append-only trigger held off.
    R"sql(
ALTER TABLE runs ADD COLUMN plan_sha256 text, ADD COLUMN limits_sha256 text, ADD COLUMN simulated boolean NOT NULL DEFAULT false;
ALTER TABLE runs DISABLE TRIGGER runs_append_only;
UPDATE runs SET simulated = true WHERE station_id IN ('sim', 'sim-bench');
ALTER TABLE runs ENABLE TRIGGER runs_append_only;
)sql",
    // 3: each run's attempt (RunInfo::attempt), the runs already there numbered in the order they
    // began, with the append-only trigger held off as in 2.
    R"sql(
ALTER TABLE runs ADD COLUMN attempt integer;
ALTER TABLE runs DISABLE TRIGGER runs_append_only;
UPDATE runs r SET attempt = 1 + (SELECT COUNT(*) FROM runs e LEFT JOIN run_ends x ON x.run_id = e.id
  WHERE e.dut_serial = r.dut_serial AND e.kind = r.kind AND (e.started, e.id) < (r.started, r.id) AND COALESCE(x.outcome, '') <> 'ABORTED');
ALTER TABLE runs ENABLE TRIGGER runs_append_only;
)sql",
};

constexpr long long kMigrationLock = 0x6c64767269670001;  // "ldvrig" and 1: pg_advisory_xact_lock's key

using Result = std::unique_ptr<PGresult, decltype(&PQclear)>;

constexpr const char* kInsertRun =
    "INSERT INTO runs (id, kind, dut_serial, station_id, operator, started, software, record_path, plan, limits, plan_sha256,"
    " limits_sha256, simulated, attempt) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, $14)";

// A parameter: text, or SQL NULL.
using Param = std::optional<std::string>;
Param number(const std::optional<double>& v) { return v ? Param(fmt::format("{:.17g}", *v)) : std::nullopt; }
Param text_or_null(const std::string& s) { return s.empty() ? std::nullopt : Param(s); }

class PostgresResultStore : public ResultStore {
 public:
  explicit PostgresResultStore(const std::string& conninfo) : where_(without_password(conninfo)) {
    // Ours first, so that the conninfo's own settings (expanded from "dbname") override them.
    const std::array<const char*, 7> keys{"connect_timeout", "application_name", "keepalives_idle", "keepalives_interval",
                                          "keepalives_count", "dbname", nullptr};
    const std::array<const char*, 7> values{"10", "ldvrig", "10", "5", "3", conninfo.c_str(), nullptr};
    conn_ = PQconnectdbParams(keys.data(), values.data(), 1);
    if (conn_ == nullptr) throw std::runtime_error(where_ + ": cannot connect to the results database: out of memory");
    PQsetNoticeProcessor(conn_, [](void*, const char*) {}, nullptr);  // the migration's notices are not the user's
    try {
      if (PQstatus(conn_) != CONNECTION_OK) throw std::runtime_error(where_ + ": cannot connect to the results database: " + error());
      exec("SET statement_timeout = '60s'");
      migrate();
    } catch (...) {
      PQfinish(conn_);
      throw;
    }
  }
  ~PostgresResultStore() override { PQfinish(conn_); }
  PostgresResultStore(const PostgresResultStore&) = delete;
  PostgresResultStore& operator=(const PostgresResultStore&) = delete;

  int next_attempt(const std::string& dut_serial, const std::string& kind) override {
    const Result r = query("SELECT 1 + COUNT(*) FROM runs r LEFT JOIN run_ends e ON e.run_id = r.id"
                           " WHERE r.dut_serial = $1 AND r.kind = $2 AND COALESCE(e.outcome, '') <> 'ABORTED'",
                           {dut_serial, kind});
    return std::stoi(PQgetvalue(r.get(), 0, 0));
  }

  void begin_run(const RunInfo& r) override { insert_run(r); }

  void add_phase(const std::string& run_id, const PhaseRecord& p) override {
    in_transaction([&] { insert_phase(run_id, p); });
  }

  void end_run(const std::string& run_id, TestOutcome outcome, const std::string& ended, const std::string& why) override {
    insert_end(run_id, to_string(outcome), ended, why);
  }

  bool add_finished_run(const RunSummary& run, const std::vector<PhaseRecord>& phases) override {
    bool added = false;
    in_transaction([&] {
      // A sync of the same run beside this one waits here until it commits, then finds the run.
      const Result inserted = query((std::string(kInsertRun) + " ON CONFLICT (id) DO NOTHING RETURNING id").c_str(), run_params(run.info));
      if (PQntuples(inserted.get()) == 0) {
        const Result end = query("SELECT 1 FROM run_ends WHERE run_id = $1", {run.info.id});
        if (PQntuples(end.get()) == 0) throw std::runtime_error(where_ + ": holds run " + run.info.id + " unfinished: not overwritten");
        return;
      }
      for (const PhaseRecord& p : phases) insert_phase(run.info.id, p);
      insert_end(run.info.id, run.outcome, run.ended, run.ended_because);
      added = true;
    });
    return added;
  }

  void mark_synced(const std::string& run_id, const std::string& target) override {
    query("INSERT INTO sync_log (run_id, target) VALUES ($1, $2) ON CONFLICT DO NOTHING", {run_id, target});
  }

  std::vector<RunSummary> runs(const RunFilter& f) override {
    const Result r = query(
        "SELECT r.id, r.kind, r.dut_serial, r.station_id, r.operator, r.started, r.software, r.record_path, e.ended, e.outcome,"
        " e.ended_because, r.plan, r.limits, (SELECT string_agg(target, chr(31) ORDER BY target) FROM sync_log s WHERE s.run_id = r.id),"
        " r.plan_sha256, r.limits_sha256, r.simulated, r.attempt"
        " FROM runs r LEFT JOIN run_ends e ON e.run_id = r.id"
        " WHERE ($1::text IS NULL OR r.dut_serial = $1) AND ($2::text IS NULL OR r.station_id = $2)"
        " AND ($3::text IS NULL OR e.outcome = $3) AND ($4::text IS NULL OR r.kind = $4)"
        " AND ($5::text IS NULL OR r.started >= $5) AND ($6::text IS NULL OR r.started <= $6)"
        " AND ($7::boolean IS NULL OR r.simulated = $7) ORDER BY r.started, r.id",
        {f.serial, f.station, f.outcome, f.kind, f.since, f.until, f.simulated ? Param(*f.simulated ? "true" : "false") : std::nullopt});
    std::vector<RunSummary> out;
    for (int i = 0, n = PQntuples(r.get()); i < n; ++i) {
      const auto t = [&](int c) { return std::string(PQgetvalue(r.get(), i, c)); };
      RunSummary s;
      s.info = {t(0), t(1), t(2), t(3), t(4), t(5), t(6), t(7), t(11), t(12), t(14), t(15), t(16) == "t", t(17).empty() ? 0 : std::stoi(t(17))};
      s.ended = t(8);
      s.outcome = t(9);
      s.ended_because = t(10);
      s.synced_to = split_joined(t(13));
      out.push_back(std::move(s));
    }
    return out;
  }

  std::vector<PhaseRecord> phases(const std::string& run_id) override {
    const Result p = query("SELECT name, outcome, started, ended, error FROM phases WHERE run_id = $1 ORDER BY seq", {run_id});
    std::vector<PhaseRecord> out;
    for (int i = 0, n = PQntuples(p.get()); i < n; ++i) {
      const auto t = [&](int c) { return std::string(PQgetvalue(p.get(), i, c)); };
      out.push_back({t(0), phase_outcome_from(t(1)), t(2), t(3), t(4), {}});
    }
    const Result m = query("SELECT phase_seq, name, value, unit, low, high, outcome FROM measurements WHERE run_id = $1"
                           " ORDER BY phase_seq, seq",
                           {run_id});
    for (int i = 0, n = PQntuples(m.get()); i < n; ++i) {
      const auto t = [&](int c) { return std::string(PQgetvalue(m.get(), i, c)); };
      const auto real = [&](int c) { return PQgetisnull(m.get(), i, c) ? std::nullopt : std::optional<double>(std::strtod(PQgetvalue(m.get(), i, c), nullptr)); };
      const auto seq = static_cast<std::size_t>(std::stoul(t(0)));
      if (seq >= out.size()) throw std::runtime_error(where_ + ": run " + run_id + " has a measurement of a phase it lacks");
      PhaseRecord& phase = out[seq];
      phase.measurements.push_back({t(1), t(3), phase.name, real(2), real(4), real(5), measurement_outcome_from(t(6))});
    }
    return out;
  }

 private:
  static std::vector<Param> run_params(const RunInfo& r) {
    return {r.id,   r.kind,  r.dut_serial,  r.station_id,    r.operator_name, r.started, r.software, r.record_path,
            r.plan, r.limits, text_or_null(r.plan_sha256), text_or_null(r.limits_sha256), std::string(r.simulated ? "true" : "false"),
            r.attempt > 0 ? Param(std::to_string(r.attempt)) : std::nullopt};
  }

  void insert_run(const RunInfo& r) { query(kInsertRun, run_params(r)); }

  // The next seq of the run's phases is read inside the caller's transaction; the measurements go
  // in one statement (arrays unnested), so that a phase costs three round trips however many it has.
  void insert_phase(const std::string& run_id, const PhaseRecord& p) {
    const Result count = query("SELECT COUNT(*) FROM phases WHERE run_id = $1", {run_id});
    const std::string seq = PQgetvalue(count.get(), 0, 0);
    query("INSERT INTO phases (run_id, seq, name, outcome, started, ended, error) VALUES ($1, $2, $3, $4, $5, $6, $7)",
          {run_id, seq, p.name, std::string(to_string(p.outcome)), p.started, p.ended, p.error});
    if (p.measurements.empty()) return;
    std::array<std::string, 6> arrays;  // name, value, unit, low, high, outcome: PostgreSQL array literals
    for (const Measurement& m : p.measurements) {
      const std::array<Param, 6> row{m.name, number(m.value), m.unit, number(m.low), number(m.high), std::string(to_string(m.outcome))};
      for (std::size_t c = 0; c < arrays.size(); ++c) arrays[c] += (arrays[c].empty() ? "" : ",") + array_element(row[c]);
    }
    query("INSERT INTO measurements (run_id, phase_seq, seq, name, value, unit, low, high, outcome)"
          " SELECT $1, $2, ord - 1, n, v, u, lo, hi, o FROM unnest($3::text[], $4::float8[], $5::text[], $6::float8[], $7::float8[],"
          " $8::text[]) WITH ORDINALITY AS m(n, v, u, lo, hi, o, ord)",
          {run_id, seq, "{" + arrays[0] + "}", "{" + arrays[1] + "}", "{" + arrays[2] + "}", "{" + arrays[3] + "}",
           "{" + arrays[4] + "}", "{" + arrays[5] + "}"});
  }

  // An element of an array literal: NULL, or double-quoted with " and \ escaped.
  static std::string array_element(const Param& v) {
    if (!v) return "NULL";
    std::string q = "\"";
    for (char c : *v) q += (c == '"' || c == '\\') ? std::string{'\\', c} : std::string(1, c);
    return q + "\"";
  }

  void insert_end(const std::string& run_id, const std::string& outcome, const std::string& ended, const std::string& why) {
    query("INSERT INTO run_ends (run_id, ended, outcome, ended_because) VALUES ($1, $2, $3, $4)", {run_id, ended, outcome, text_or_null(why)});
  }

  Result query(const char* sql, const std::vector<Param>& params) {
    std::vector<const char*> values;
    for (const Param& p : params) {
      if (p && !is_valid_utf8(*p)) throw std::invalid_argument(where_ + ": a value is not valid UTF-8: " + *p);
      values.push_back(p ? p->c_str() : nullptr);
    }
    Result r(PQexecParams(conn_, sql, static_cast<int>(values.size()), nullptr, values.data(), nullptr, nullptr, 0), &PQclear);
    const ExecStatusType status = r ? PQresultStatus(r.get()) : PGRES_FATAL_ERROR;
    if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) throw std::runtime_error(where_ + ": " + error_of(r.get()));
    return r;
  }

  void exec(const std::string& sql) {
    const Result r(PQexec(conn_, sql.c_str()), &PQclear);
    const ExecStatusType status = r ? PQresultStatus(r.get()) : PGRES_FATAL_ERROR;
    if (status != PGRES_COMMAND_OK && status != PGRES_TUPLES_OK) throw std::runtime_error(where_ + ": " + error_of(r.get()));
  }

  std::string error() const {
    std::string e = PQerrorMessage(conn_);
    while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) e.pop_back();
    return e;
  }
  std::string error_of(const PGresult* r) const {
    std::string e = r ? PQresultErrorMessage(r) : "";
    while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) e.pop_back();
    return e.empty() ? error() : e;
  }

  template <class Work>
  void in_transaction(Work&& work) {
    exec("BEGIN");
    try {
      work();
      exec("COMMIT");
    } catch (...) {
      PQclear(PQexec(conn_, "ROLLBACK"));  // on a dead connection this fails too: the server rolls back
      throw;
    }
  }

  std::size_t schema_version() {
    const Result exists = query("SELECT to_regclass('ldvrig_schema') IS NOT NULL", {});
    if (std::string(PQgetvalue(exists.get(), 0, 0)) != "t") return 0;
    const Result v = query("SELECT COALESCE(MAX(version), 0) FROM ldvrig_schema", {});
    const auto version = static_cast<std::size_t>(std::stoul(PQgetvalue(v.get(), 0, 0)));
    if (version > kMigrations.size())
      throw std::runtime_error(fmt::format("{}: the results database has schema version {}, newer than this ldvrig's {}: update ldvrig",
                                           where_, version, kMigrations.size()));
    return version;
  }

  // A current database is only read (a station's role may do no more); an older one is migrated
  // under the advisory lock, the version read again inside it, so that stations connecting at
  // once migrate it once.
  void migrate() {
    const std::size_t found = schema_version();
    if (found == kMigrations.size()) return;
    try {
      in_transaction([&] {
        query("SELECT pg_advisory_xact_lock($1)", {std::to_string(kMigrationLock)});
        exec("CREATE TABLE IF NOT EXISTS ldvrig_schema (version integer NOT NULL, applied timestamptz NOT NULL DEFAULT now())");
        for (std::size_t i = schema_version(); i < kMigrations.size(); ++i) {
          exec(kMigrations[i]);
          query("INSERT INTO ldvrig_schema (version) VALUES ($1)", {std::to_string(i + 1)});
        }
      });
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(fmt::format("{}\nthe results database has schema version {} and this ldvrig needs {}: connect once as "
                                           "the database's owner (ldvrig results list --db ...) to migrate it (docs/results.md)",
                                           e.what(), found, kMigrations.size()));
    }
  }

  std::string where_;
  PGconn* conn_ = nullptr;
};

}  // namespace

std::unique_ptr<ResultStore> open_postgres_store(const std::string& conninfo) { return std::make_unique<PostgresResultStore>(conninfo); }

}  // namespace ldvrig::rig
