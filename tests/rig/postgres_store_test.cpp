// The PostgreSQL result store against a real server (the throw-away cluster of
// scripts/with-postgres.sh): the same results as the SQLite store, migrations, the append-only
// roles, and sync from a station's SQLite.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "ldvrig/rig/records/result_store.hpp"
#include "ldvrig/rig/records/result_sync.hpp"
#include "postgres_cluster.hpp"
#include "synthetic_fleet.hpp"

namespace ldvrig::rig {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using test::Sql;
using test::TestDatabase;

std::filesystem::path scratch() { return test::scratch_for_this_test("ldvrig-pg"); }

// Everything a run's summary holds but where it was synced to, which differs between a station's store and the shared one.
std::string summary_text(const RunSummary& r) {
  const RunInfo& i = r.info;
  return i.id + "|" + i.kind + "|" + i.dut_serial + "|" + i.station_id + "|" + i.operator_name + "|" + i.started + "|" + i.software +
         "|" + i.record_path + "|" + i.plan + "|" + i.limits + "|" + i.plan_sha256 + "|" + i.limits_sha256 + "|" +
         (i.simulated ? "simulated" : "real") + "|" + std::to_string(i.attempt) + "|" + r.ended + "|" + r.outcome + "|" + r.ended_because;
}

std::string phases_text(ResultStore& store, const std::string& id) {
  std::string out;
  for (const PhaseRecord& p : store.phases(id)) {
    out += p.name + " " + to_string(p.outcome) + " " + p.started + " " + p.ended + " " + p.error + "\n";
    for (const Measurement& m : p.measurements)
      out += "  " + m.name + " " + m.unit + " " + m.phase + " " + (m.value ? std::to_string(*m.value) : "null") + " " +
             (m.low ? std::to_string(*m.low) : "-") + " " + (m.high ? std::to_string(*m.high) : "-") + " " + to_string(m.outcome) + "\n";
  }
  return out;
}

std::vector<std::string> ids(const std::vector<RunSummary>& runs) {
  std::vector<std::string> out;
  for (const RunSummary& r : runs) out.push_back(r.info.id);
  return out;
}

TEST(PostgresStore, KeepsWhatTheSqliteStoreKeeps) {
  TestDatabase db;
  const auto dir = scratch();
  const auto pg = open_postgres_store(db.uri());
  const auto lite = open_sqlite_store(dir / "station.db");
  testing::FleetOptions o;
  o.stations = 2;
  o.runs_per_station = 6;
  o.first_failure_share = 0.3;
  testing::write_fleet(*pg, o);
  testing::write_fleet(*lite, o);
  // One run left unfinished, one ended with a reason and a phase error, one with a NULL value.
  for (ResultStore* store : {static_cast<ResultStore*>(pg.get()), static_cast<ResultStore*>(lite.get())}) {
    RunInfo open = testing::fat_run_info("fat-OPEN", "LDV-OPEN", "ST-09", "2026-11-05T10:00:00Z");
    open.record_path = "/r/open.json";
    open.simulated = true;
    store->begin_run(open);
    RunInfo error = testing::fat_run_info("fat-ERR", "LDV-ERR", "ST-09", "2026-11-05T11:00:00Z");
    error.operator_name = "op \"quoted\"";
    error.attempt = store->next_attempt("LDV-ERR", "fat");
    store->begin_run(error);
    store->add_phase("fat-ERR", {"bench_fit", PhaseOutcome::kError, "a", "b", "the LDV went away, \\ and \"so\"",
                                 {{"dtheta1_deg", "deg", "bench_fit", std::nullopt, -1.0, std::nullopt, MeasurementOutcome::kUnset}}});
    store->end_run("fat-ERR", TestOutcome::kError, "2026-11-05T11:01:00Z", "the disk filled");
  }
  const auto pg_runs = pg->runs({}), lite_runs = lite->runs({});
  ASSERT_EQ(pg_runs.size(), lite_runs.size());
  ASSERT_EQ(pg_runs.size(), 2 * 6 + 2u);
  for (std::size_t i = 0; i < pg_runs.size(); ++i) {
    EXPECT_EQ(summary_text(pg_runs[i]), summary_text(lite_runs[i]));
    EXPECT_EQ(phases_text(*pg, pg_runs[i].info.id), phases_text(*lite, lite_runs[i].info.id));
  }
  EXPECT_EQ(phases_text(*pg, "fat-ERR"), phases_text(*lite, "fat-ERR"));
  EXPECT_EQ(pg->next_attempt("LDV-ERR", "fat"), 2);  // the ERROR was an attempt
  EXPECT_EQ(lite->next_attempt("LDV-ERR", "fat"), 2);
  EXPECT_EQ(pg->next_attempt("LDV-ERR", "checkout"), 1);
  EXPECT_THAT(phases_text(*pg, "fat-ERR"), HasSubstr("the LDV went away, \\ and \"so\""));
  for (const RunFilter& f : {RunFilter{pg_runs[3].info.dut_serial, {}, {}, {}, {}, {}, {}}, RunFilter{{}, "ST-02", {}, {}, {}, {}, {}},
                             RunFilter{{}, {}, "FAIL", {}, {}, {}, {}}, RunFilter{{}, {}, {}, "fat", "2026-11-02T01:00", "2026-11-02T03:00:00Z", {}},
                             RunFilter{{}, {}, {}, {}, {}, {}, true}, RunFilter{{}, "ST-09", {}, {}, {}, {}, false}}) {
    EXPECT_EQ(ids(pg->runs(f)), ids(lite->runs(f)));
    EXPECT_FALSE(pg->runs(f).empty());
  }
}

// docs/results.md's table of the schema, row by row, against the database's own columns.
TEST(PostgresStore, TheSchemaIsTheOneDocsResultsMdGives) {
  TestDatabase db;
  open_postgres_store(db.uri());
  std::ifstream doc(std::string(LDVRIG_DOCS_DIR) + "/results.md");
  std::string line;
  std::map<std::string, std::string> documented;
  bool in_table = false;
  while (std::getline(doc, line)) {
    if (line == "| table | columns |") in_table = true;
    else if (in_table && line.rfind("| ", 0) == 0 && line.find("---") == std::string::npos) {
      const std::size_t bar = line.find(" | ");
      documented[line.substr(2, bar - 2)] = line.substr(bar + 3, line.size() - bar - 5);
    } else if (in_table && line.rfind("|", 0) != 0) break;
  }
  ASSERT_EQ(documented.size(), 6u);
  std::map<std::string, std::string> actual;
  for (const auto& row : Sql(db.uri()).rows("SELECT table_name, string_agg(column_name, ', ' ORDER BY ordinal_position) FROM "
                                            "information_schema.columns WHERE table_schema = 'public' GROUP BY table_name"))
    actual[row[0]] = row[1];
  EXPECT_EQ(actual, documented);
}

TEST(PostgresStore, StationsConnectingAtOnceMigrateTheDatabaseOnce) {
  TestDatabase db;
  std::vector<std::thread> stations;
  std::atomic<int> failed{0};
  for (int i = 0; i < 6; ++i)
    stations.emplace_back([&] {
      try {
        open_postgres_store(db.uri());
      } catch (...) {
        ++failed;
      }
    });
  for (auto& t : stations) t.join();
  EXPECT_EQ(failed, 0);
  Sql sql(db.uri());
  EXPECT_EQ(sql.value("SELECT COUNT(*) FROM ldvrig_schema"), "3");  // each migration once
  EXPECT_EQ(sql.value("SELECT COUNT(*) FROM pg_roles WHERE rolname IN ('ldvrig_station', 'ldvrig_reader')"), "2");
}

// A database of schema 2 (before attempts) is migrated by its owner, its runs numbered in the order
// they began, an ABORTED run no attempt of its own, with the append-only rule back in force after.
TEST(PostgresStore, ADatabaseOfSchemaTwoIsMigratedAndItsAttemptsNumbered) {
  TestDatabase db;
  {
    const auto store = open_postgres_store(db.uri());
    int n = 0;
    for (const TestOutcome o : {TestOutcome::kFail, TestOutcome::kAborted, TestOutcome::kPass}) {
      const std::string id = "fat-E-" + std::to_string(++n);
      store->begin_run(testing::fat_run_info(id, "LDV-E", "ST-01", "2026-11-0" + std::to_string(n) + "T00:00:00Z"));
      store->end_run(id, o, "2026-11-0" + std::to_string(n) + "T00:05:00Z", "");
    }
  }
  Sql admin(db.uri());  // back to schema 2, as an older ldvrig left it
  admin.rows("ALTER TABLE runs DROP COLUMN attempt");
  admin.rows("DELETE FROM ldvrig_schema WHERE version = 3");
  const auto store = open_postgres_store(db.uri());
  std::vector<int> attempts;
  for (const RunSummary& r : store->runs({})) attempts.push_back(r.info.attempt);
  EXPECT_EQ(attempts, (std::vector<int>{1, 2, 2}));
  EXPECT_EQ(store->next_attempt("LDV-E", "fat"), 3);
  EXPECT_THAT(admin.error_of("UPDATE runs SET attempt = 9"), HasSubstr("append-only"));
}

TEST(PostgresStore, ADatabaseOfANewerLdvrigIsRefusedNamingBothVersions) {
  TestDatabase db;
  open_postgres_store(db.uri());
  Sql(db.uri()).rows("INSERT INTO ldvrig_schema (version) VALUES (7)");
  try {
    open_postgres_store(db.uri());
    FAIL() << "opened a database of schema version 7";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("schema version 7, newer than this ldvrig's 3: update ldvrig"));
  }
}

TEST(PostgresStore, AStationRoleAddsRunsButCannotAlterAFinishedOne) {
  TestDatabase db;
  open_postgres_store(db.uri());  // the owner migrates it
  Sql admin(db.uri());
  const std::string role = test::make_station_role(admin, "st_" + db.name().substr(2, 20), "s3cret-station");
  const auto station = open_postgres_store(db.uri(role, "s3cret-station"));
  testing::FleetOptions o;
  o.stations = 1;
  const std::vector<std::string> written = testing::write_station_runs(*station, o, 0, 2);
  ASSERT_EQ(station->runs({}).size(), 2u);
  const std::string id = written.front();

  Sql as_station(db.uri(role, "s3cret-station"));
  for (const std::string& attempt :
       {"UPDATE run_ends SET outcome = 'PASS' WHERE run_id = '" + id + "'", "DELETE FROM run_ends WHERE run_id = '" + id + "'",
        "UPDATE measurements SET value = 0 WHERE run_id = '" + id + "'", "DELETE FROM measurements WHERE run_id = '" + id + "'",
        "UPDATE runs SET dut_serial = 'X' WHERE id = '" + id + "'", "DELETE FROM runs WHERE id = '" + id + "'",
        std::string("TRUNCATE runs CASCADE"), std::string("DROP TABLE run_ends CASCADE"), std::string("ALTER TABLE runs DISABLE TRIGGER ALL")})
    EXPECT_THAT(as_station.error_of(attempt), ::testing::AnyOf(HasSubstr("permission denied"), HasSubstr("must be owner"))) << attempt;
  // Inserting more into a finished run: refused by the schema, for the station and the owner alike.
  for (Sql* who : {&as_station, &admin}) {
    EXPECT_THAT(who->error_of("INSERT INTO phases (run_id, seq, name, outcome, started, ended) VALUES ('" + id + "', 99, 'late', 'PASS', 'a', 'b')"),
                HasSubstr("is finished"));
    EXPECT_THAT(who->error_of("INSERT INTO run_ends (run_id, ended, outcome) VALUES ('" + id + "', 'x', 'PASS')"), HasSubstr("duplicate key"));
  }
  // The owner's own updates are refused too: the triggers make the tables append-only.
  EXPECT_THAT(admin.error_of("UPDATE run_ends SET outcome = 'PASS' WHERE run_id = '" + id + "'"), HasSubstr("append-only"));
  EXPECT_THAT(admin.error_of("DELETE FROM measurements WHERE run_id = '" + id + "'"), HasSubstr("append-only"));
  EXPECT_EQ(phases_text(*station, id), phases_text(*open_postgres_store(db.uri()), id));
}

TEST(PostgresStore, AStationCannotMigrateAndIsToldWhoCan) {
  TestDatabase db;
  TestDatabase other("_2");  // the group roles exist once any database is migrated
  open_postgres_store(other.uri());
  Sql admin(db.uri());
  const std::string role = test::make_station_role(admin, "sm_" + db.name().substr(2, 20), "pw-m");
  try {
    open_postgres_store(db.uri(role, "pw-m"));
    FAIL() << "a station's role migrated a database";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("schema version 0 and this ldvrig needs 3: connect once as the database's owner"));
    EXPECT_THAT(e.what(), Not(HasSubstr("pw-m")));
  }
}

TEST(ResultSync, IsIdempotentAndNeverSendsAnUnfinishedRun) {
  TestDatabase db;
  const auto dir = scratch();
  const auto local = open_sqlite_store(dir / "station.db");
  const auto shared = open_postgres_store(db.uri());
  testing::FleetOptions o;
  o.stations = 1;
  testing::write_station_runs(*local, o, 0, 5);
  RunInfo running = testing::fat_run_info("fat-RUNNING", "LDV-R", "ST-01", "2026-11-09T00:00:00Z");
  running.attempt = 3;  // as the station numbered it: sync keeps it
  local->begin_run(running);
  // A simulated bench's run goes only when asked for.
  RunInfo simulated = testing::fat_run_info("fat-SIM", "LDV-SIM-0001", "sim", "2026-11-09T01:00:00Z");
  simulated.simulated = true;
  local->begin_run(simulated);
  local->end_run("fat-SIM", TestOutcome::kPass, "2026-11-09T01:05:00Z", "");
  local->add_phase("fat-RUNNING", {"identify", PhaseOutcome::kPass, "a", "b", "", {}});
  const std::string target = "postgresql://shared";
  SyncReport first;
  sync_results(*local, *shared, target, false, first);
  EXPECT_EQ(first.uploaded, 5u);
  EXPECT_EQ(first.unfinished, 1u);
  EXPECT_EQ(first.simulated, 1u);
  EXPECT_EQ(shared->runs({}).size(), 5u);
  for (const RunSummary& r : local->runs({}))
    EXPECT_EQ(r.synced_to, r.outcome.empty() || r.info.simulated ? std::vector<std::string>{} : std::vector<std::string>{target});
  SyncReport second;
  sync_results(*local, *shared, target, false, second);
  EXPECT_EQ(second.uploaded, 0u);
  EXPECT_EQ(second.before, 5u);
  SyncReport with_simulated;
  sync_results(*local, *shared, target, true, with_simulated);
  EXPECT_EQ(with_simulated.uploaded, 1u);
  EXPECT_EQ(with_simulated.simulated, 0u);
  ASSERT_EQ(shared->runs({{}, {}, {}, {}, {}, {}, true}).size(), 1u);  // marked simulated there too
  // The running run ends: the next sync takes it, with every phase.
  local->add_phase("fat-RUNNING", {"bench_fit", PhaseOutcome::kFail, "c", "d", "", {}});
  local->end_run("fat-RUNNING", TestOutcome::kFail, "2026-11-09T00:10:00Z", "");
  SyncReport third;
  sync_results(*local, *shared, target, false, third);
  EXPECT_EQ(third.uploaded, 1u);
  EXPECT_EQ(phases_text(*shared, "fat-RUNNING"), phases_text(*local, "fat-RUNNING"));
  EXPECT_EQ(shared->runs({"LDV-R", {}, {}, {}, {}, {}, {}}).at(0).info.attempt, 3);
  // A sync cut short after the server's commit but before the station's mark: the run is only marked.
  const auto other_station = open_sqlite_store(dir / "other.db");
  const std::vector<std::string> more = testing::write_station_runs(*other_station, o, 1, 2);
  const auto all = other_station->runs({});
  shared->add_finished_run(all.front(), other_station->phases(all.front().info.id));
  SyncReport resumed;
  sync_results(*other_station, *shared, target, false, resumed);
  EXPECT_EQ(resumed.already_there, 1u);
  EXPECT_EQ(resumed.uploaded, 1u);
  EXPECT_EQ(shared->runs({}).size(), 9u);
}

TEST(ResultSync, ARunReachesTheServerWholeOrNotAtAll) {
  TestDatabase db;
  const auto dir = scratch();
  const auto local = open_sqlite_store(dir / "station.db");
  testing::FleetOptions o;
  o.stations = 1;
  const std::vector<std::string> written = testing::write_station_runs(*local, o, 0, 4);
  const auto shared = open_postgres_store(db.uri());
  // The server fails in the middle of the third run's upload (its bench_fit's measurements).
  Sql admin(db.uri());
  admin.rows("CREATE FUNCTION fail_third() RETURNS trigger LANGUAGE plpgsql AS $$ BEGIN IF NEW.run_id = '" + written[2] +
             "' THEN RAISE EXCEPTION 'the server went away'; END IF; RETURN NEW; END $$");
  admin.rows("CREATE TRIGGER fail_third BEFORE INSERT ON measurements FOR EACH ROW WHEN (NEW.name = 'scale') EXECUTE FUNCTION fail_third()");
  SyncReport report;
  EXPECT_THROW(sync_results(*local, *shared, "pg", false, report), std::runtime_error);
  EXPECT_EQ(report.uploaded, 2u);
  EXPECT_EQ(admin.value("SELECT COUNT(*) FROM runs WHERE id = '" + written[2] + "'"), "0");
  EXPECT_EQ(admin.value("SELECT COUNT(*) FROM phases WHERE run_id = '" + written[2] + "'"), "0");
  EXPECT_EQ(admin.value("SELECT COUNT(*) FROM runs"), "2");
  admin.rows("DROP TRIGGER fail_third ON measurements");
  SyncReport again;
  sync_results(*local, *shared, "pg", false, again);
  EXPECT_EQ(again.before, 2u);
  EXPECT_EQ(again.uploaded, 2u);
  for (const std::string& id : written) EXPECT_EQ(phases_text(*shared, id), phases_text(*local, id));
}

}  // namespace
}  // namespace ldvrig::rig
