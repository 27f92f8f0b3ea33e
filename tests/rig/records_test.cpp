// The records: run ids, the results store under concurrent stations, and text that must be UTF-8.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <set>
#include <string>

#include "ldvrig/rig/files/utf8.hpp"
#include "ldvrig/rig/records/database_name.hpp"
#include "ldvrig/rig/records/result_store.hpp"
#include "ldvrig/rig/records/run_id.hpp"
#include "synthetic_fleet.hpp"

using namespace ldvrig::rig;
using ::testing::HasSubstr;

TEST(RunId, UniqueWithinAMillisecondAndShapedAsAUuidV7) {
  std::set<std::string> ids;
  for (int i = 0; i < 10000; ++i) ids.insert(new_run_id("fat", "LDV-SIM-0001"));
  EXPECT_EQ(ids.size(), 10000u);
  const std::string id = new_run_id("fat", "LDV-SIM-0001");
  ASSERT_EQ(id.rfind("fat-LDV-SIM-0001-", 0), 0u) << id;
  const std::string uuid = id.substr(std::string("fat-LDV-SIM-0001-").size());
  ASSERT_EQ(uuid.size(), 36u);
  EXPECT_EQ(uuid[14], '7');                                      // version 7
  EXPECT_NE(std::string("89ab").find(uuid[19]), std::string::npos);  // variant 10
  EXPECT_LT(new_uuid_v7().substr(0, 13), new_uuid_v7().substr(0, 8) + "-ffff");  // time first: ids sort by time
}

namespace {

RunInfo a_run(const std::string& id) { return ldvrig::testing::fat_run_info(id, "LDV-SIM-0001", "station", "2026-12-15T00:00:00Z"); }

}  // namespace

// Eight stations (processes) open one fresh database at the same moment and each writes a whole run:
// every run lands, none waits past the busy timeout, and the schema is migrated once.
TEST(SqliteResultStore, EightStationsAtOnceOnAFreshDatabaseAllLand) {
  for (int trial = 0; trial < 5; ++trial) {
    const std::filesystem::path db =
        std::filesystem::temp_directory_path() / ("results-" + std::to_string(getpid()) + "-" + std::to_string(trial) + ".db");
    std::filesystem::remove(db);
    int go[2];
    ASSERT_EQ(pipe(go), 0);
    std::vector<pid_t> children;
    for (int k = 0; k < 8; ++k) {
      const pid_t pid = fork();
      if (pid == 0) {
        close(go[1]);
        char c;
        if (read(go[0], &c, 1) != 0) _exit(3);  // released all at once when the parent closes its end
        try {
          const auto store = open_sqlite_store(db);
          const RunInfo r = a_run(new_run_id("fat", "LDV-SIM-0001"));
          store->begin_run(r);
          for (int p = 0; p < 3; ++p) store->add_phase(r.id, {"phase" + std::to_string(p), PhaseOutcome::kPass, r.started, r.started, "", {}});
          store->end_run(r.id, TestOutcome::kPass, r.started, "");
        } catch (const std::exception& e) {
          std::fprintf(stderr, "station %d: %s\n", k, e.what());
          _exit(1);
        }
        _exit(0);
      }
      children.push_back(pid);
    }
    close(go[0]);
    close(go[1]);
    for (const pid_t pid : children) {
      int status = 0;
      waitpid(pid, &status, 0);
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "trial " << trial;
    }
    const auto store = open_sqlite_store(db);
    const auto runs = store->runs({});
    EXPECT_EQ(runs.size(), 8u) << "trial " << trial;
    for (const auto& r : runs) EXPECT_EQ(store->phases(r.info.id).size(), 3u);
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db.string() + suffix);
  }
}

// A station's database as ldvrig wrote it at schema 4 (before the hashes and the simulated mark):
// opened, it is migrated in place; its runs of the simulated bench's station ids are marked
// simulated, the others real, and none has a hash; a new run keeps both.
TEST(SqliteResultStore, ADatabaseOfSchemaFourIsMigratedItsSimulatedRunsMarkedAndItsAttemptsNumbered) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / ("ldvrig-v4-" + std::to_string(getpid()) + ".db");
  std::filesystem::remove(file);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  const char* v4 =
      "CREATE TABLE runs (id TEXT PRIMARY KEY, kind TEXT NOT NULL, dut_serial TEXT NOT NULL, station_id TEXT NOT NULL,"
      " operator TEXT NOT NULL, started TEXT NOT NULL, ended TEXT, outcome TEXT, software TEXT NOT NULL, record_path TEXT,"
      " ended_because TEXT, plan TEXT, limits TEXT);"
      "CREATE TABLE phases (run_id TEXT NOT NULL REFERENCES runs(id), seq INTEGER NOT NULL, name TEXT NOT NULL,"
      " outcome TEXT NOT NULL, started TEXT NOT NULL, ended TEXT NOT NULL, error TEXT, PRIMARY KEY (run_id, seq));"
      "CREATE TABLE measurements (run_id TEXT NOT NULL REFERENCES runs(id), phase TEXT NOT NULL, name TEXT NOT NULL,"
      " value REAL, unit TEXT NOT NULL, low REAL, high REAL, outcome TEXT NOT NULL);"
      "CREATE TABLE sync_log (run_id TEXT NOT NULL REFERENCES runs(id), target TEXT NOT NULL, synced TEXT NOT NULL,"
      " PRIMARY KEY (run_id, target));"
      "INSERT INTO runs VALUES ('fat-a', 'fat', 'LDV-A', 'sim', 'op', '2026-11-01T00:00:00Z', '2026-11-01T00:05:00Z', 'PASS', '{}', '',"
      " NULL, 'fat 1.2', 'l 1');"
      "INSERT INTO runs VALUES ('fat-b', 'fat', 'LDV-B', 'ST-1', 'op', '2026-11-01T01:00:00Z', '2026-11-01T01:05:00Z', 'FAIL', '{}', '',"
      " NULL, 'fat 1.2', 'l 1');"
      "INSERT INTO runs VALUES ('fat-b2', 'fat', 'LDV-B', 'ST-1', 'op', '2026-11-01T02:00:00Z', '2026-11-01T02:05:00Z', 'ABORTED', '{}',"
      " '', NULL, 'fat 1.2', 'l 1');"
      "INSERT INTO runs VALUES ('fat-b3', 'fat', 'LDV-B', 'ST-1', 'op', '2026-11-01T02:00:00Z', '2026-11-01T02:15:00Z', 'PASS', '{}',"
      " '', NULL, 'fat 1.2', 'l 1');"
      "PRAGMA user_version = 4;";
  ASSERT_EQ(sqlite3_exec(db, v4, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);

  const auto store = open_sqlite_store(file);
  RunInfo now = a_run("fat-c");
  now.started = "2026-12-01T00:00:00Z";
  now.plan_sha256 = std::string(64, 'c');
  now.limits_sha256 = std::string(64, 'd');
  store->begin_run(now);
  const std::vector<RunSummary> runs = store->runs({});
  ASSERT_EQ(runs.size(), 5u);
  EXPECT_TRUE(runs[0].info.simulated);
  EXPECT_FALSE(runs[1].info.simulated);
  EXPECT_EQ(runs[1].info.plan_sha256, "");
  EXPECT_EQ(runs[1].outcome, "FAIL");
  EXPECT_EQ(runs[4].info.plan_sha256, now.plan_sha256);
  EXPECT_EQ(runs[4].info.limits_sha256, now.limits_sha256);
  // Schema 6 numbered the attempts there were: LDV-B's FAIL, its ABORTED run (no attempt of its own)
  // and the PASS of the same second after it (the id breaks the tie).
  EXPECT_EQ(runs[0].info.attempt, 1);
  EXPECT_EQ(runs[1].info.attempt, 1);
  EXPECT_EQ(runs[2].info.attempt, 2);
  EXPECT_EQ(runs[3].info.attempt, 2);
  EXPECT_EQ(runs[3].info.id, "fat-b3");
  EXPECT_EQ(store->next_attempt("LDV-B", "fat"), 3);
  EXPECT_EQ(store->next_attempt("LDV-B", "checkout"), 1);
  RunFilter real;
  real.simulated = false;
  EXPECT_EQ(store->runs(real).size(), 4u);
  std::filesystem::remove(file);
}

TEST(SqliteResultStore, RefusesARunWhoseTextIsNotUtf8) {
  const std::filesystem::path db = std::filesystem::temp_directory_path() / ("results-utf8-" + std::to_string(getpid()) + ".db");
  std::filesystem::remove(db);
  {
    const auto store = open_sqlite_store(db);
    RunInfo r = a_run("fat-x");
    r.operator_name = "\xff\xfe";
    EXPECT_THAT([&] { store->begin_run(r); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("operator is not valid UTF-8")));
    EXPECT_TRUE(store->runs({}).empty());  // no row that its readers could not read
  }
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db.string() + suffix);
}

TEST(Utf8, WellFormedOnly) {
  EXPECT_TRUE(is_valid_utf8("tester"));
  EXPECT_TRUE(is_valid_utf8("Wáng Qí 王琦 \xF0\x9F\x98\x80"));
  EXPECT_FALSE(is_valid_utf8("\xff"));
  EXPECT_FALSE(is_valid_utf8("\xC0\xAF"));          // overlong '/'
  EXPECT_FALSE(is_valid_utf8("\xED\xA0\x80"));      // a surrogate
  EXPECT_FALSE(is_valid_utf8("\xF4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_FALSE(is_valid_utf8("ab\xE2\x82"));        // cut short
}

// Database names: which are PostgreSQL's, and each form shown without its password.
TEST(DatabaseName, PasswordsAreTakenOutOfEveryForm) {
  EXPECT_TRUE(is_postgres_name("postgresql://db.factory/ldvrig"));
  EXPECT_TRUE(is_postgres_name("postgres://u@h/d"));
  EXPECT_TRUE(is_postgres_name("service=factory"));
  EXPECT_TRUE(is_postgres_name("host=db.factory dbname=ldvrig"));
  EXPECT_FALSE(is_postgres_name("out/results.db"));
  EXPECT_FALSE(is_postgres_name("/srv/a=b/results.db"));
  EXPECT_FALSE(is_postgres_name("results=old.db"));  // not a libpq keyword: a file
  const std::vector<std::pair<std::string, std::string>> shown{
      {"postgresql://station3:s3cret@db.factory:5433/ldvrig?sslmode=require", "postgresql://station3@db.factory:5433/ldvrig?sslmode=require"},
      {"postgresql://station3:p%40ss@db/ldvrig", "postgresql://station3@db/ldvrig"},
      {"postgresql://station3@db/ldvrig?password=s3cret&sslmode=require", "postgresql://station3@db/ldvrig?sslmode=require"},
      {"postgresql:///ldvrig?password=s3cret", "postgresql:///ldvrig"},
      {"postgres://u:pw@/d?host=/tmp/x", "postgres://u@/d?host=/tmp/x"},
      {"host=db dbname=ldvrig password=s3cret user=station3", "host=db dbname=ldvrig user=station3"},
      {"host=db password = 'it\\'s s3cret' dbname=ldvrig", "host=db dbname=ldvrig"},
      {"service=factory", "service=factory"},
      {"out/results.db", "out/results.db"},
  };
  for (const auto& [given, expected] : shown) {
    EXPECT_EQ(without_password(given), expected) << given;
    EXPECT_EQ(without_password(given).find("s3cret"), std::string::npos);
  }
}
