#pragma once
// Where test results are kept: one interface, so that a factory's database server can be added
// beside the SQLite file that is the default. A run is begun, each finished phase is added in a
// transaction of its own (a crash keeps every finished phase), and the run is ended with its
// outcome; runs are found again by DUT serial, station, date and outcome. A finished run can also be
// copied whole from one store into another (results sync), and a store remembers where it was copied.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ldvrig/rig/records/outcome.hpp"

namespace ldvrig::rig {

struct RunInfo {
  std::string id;  // "fat-LDV-SIM-0001-0193c1f2-7b3a-7c41-9d2e-5f6a7b8c9d0e" (new_run_id)
  std::string kind, dut_serial, station_id, operator_name, started, software, record_path;
  std::string plan, limits;  // "NAME VERSION" of the plan and the limits file the run used
  std::string plan_sha256, limits_sha256;  // their contents' SHA-256: an edited file of the same name and version differs
  bool simulated = false;  // on a simulated bench (--sim, or a station file that says simulated = true)
  // The how-manieth test of this DUT by this procedure: 1 + its earlier runs of the kind in the
  // database the run began in, ABORTED ones left out (an aborted run is not a test: the next one is
  // the same attempt); sync keeps it. 0: not known (a run of a database older than schema 6 that
  // was copied in before its migration numbered it).
  int attempt = 0;
};

// How stats and the fleet page name a plan or limits file: "NAME VERSION (sha256 1a2b3c4d5e6f)",
// so that an edited file of the same name and version is a group of its own; without a hash (runs
// of a database older than schema 5), "NAME VERSION".
std::string versioned_label(const std::string& name_version, const std::string& sha256);

struct PhaseRecord {
  std::string name;
  PhaseOutcome outcome = PhaseOutcome::kPass;
  std::string started, ended, error;
  std::vector<Measurement> measurements;
};

struct RunSummary {
  RunInfo info;
  std::string ended;    // empty while running (or if the program died)
  std::string outcome;  // PASS, FAIL, ERROR, TIMEOUT, ABORTED, or "" while running
  std::string ended_because;  // why it ended as it did, where it did not simply run its course
  std::vector<std::string> synced_to;  // the databases (without passwords) it was copied to
};

struct RunFilter {
  std::optional<std::string> serial, station, outcome, kind;
  std::optional<std::string> since, until;  // ISO 8601 dates or times, compared as text (UTC)
  std::optional<bool> simulated;  // only runs on a simulated bench (true) or only real ones (false); empty: both
};

class ResultStore {
 public:
  virtual ~ResultStore() = default;
  // The attempt a run of this DUT and procedure that begins now has (RunInfo::attempt).
  virtual int next_attempt(const std::string& dut_serial, const std::string& kind) = 0;
  virtual void begin_run(const RunInfo& run) = 0;
  virtual void add_phase(const std::string& run_id, const PhaseRecord& phase) = 0;
  virtual void end_run(const std::string& run_id, TestOutcome outcome, const std::string& ended, const std::string& why) = 0;
  virtual std::vector<RunSummary> runs(const RunFilter& filter) = 0;
  virtual std::vector<PhaseRecord> phases(const std::string& run_id) = 0;
  // A finished run with its phases, in one transaction: whole or not at all. False (and nothing
  // written) when the store already holds it finished; an error when it holds it unfinished.
  virtual bool add_finished_run(const RunSummary& run, const std::vector<PhaseRecord>& phases) = 0;
  // That the run is now in the database named (without its password) target.
  virtual void mark_synced(const std::string& run_id, const std::string& target) = 0;
};

// SQLite in WAL mode; the schema is created or migrated to the current version on open.
std::unique_ptr<ResultStore> open_sqlite_store(const std::filesystem::path& file);
// PostgreSQL through libpq; conninfo is a URI or keyword=value string (service names, PGPASSFILE
// and the PG* environment work as in psql). The schema is migrated on connect where the role may
// (the owner's), refused when the database's is newer. Bounds: connecting 10 s unless conninfo
// says connect_timeout; a statement 60 s; a dead peer is noticed by TCP keepalives within 25 s.
std::unique_ptr<ResultStore> open_postgres_store(const std::string& conninfo);
// Either, by the name's form (database_name.hpp).
std::unique_ptr<ResultStore> open_result_store(const std::string& db);

}  // namespace ldvrig::rig
