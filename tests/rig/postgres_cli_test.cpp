// ldvrig's commands against a real PostgreSQL: the results commands read the same from either
// backend; a sync killed, and one whose server stops half-way; a FAT whose shared database is unreachable, and one
// whose shared database takes a password that must not show anywhere.
#include <dirent.h>
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "cli_helpers.hpp"
#include "ldvrig/rig/records/result_store.hpp"
#include "postgres_cluster.hpp"
#include "synthetic_fleet.hpp"

namespace ldvrig::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::filesystem::path scratch() { return test::scratch_for_this_test("ldvrig-pgcli"); }

// ldvrig run with these arguments, directly (no shell, whose own command line would show them),
// its output into files; the process ids of it and its children while it runs go to watch.
struct Direct {
  pid_t pid = -1;
  Direct(const std::vector<std::string>& args, const std::filesystem::path& dir) {
    pid = fork();
    if (pid == 0) {
      const int out = open((dir / "out.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = open((dir / "err.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(out, 1);
      dup2(err, 2);
      std::vector<char*> argv{const_cast<char*>(LDVRIG_BINARY)};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(LDVRIG_BINARY, argv.data());
      _exit(127);
    }
  }
  int wait_exit() {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
};

// Every process's command line that holds text, as ps shows them.
std::vector<std::string> command_lines_holding(const std::string& text) {
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = slurp(entry.path() / "cmdline");
    for (char& c : cmdline) c = c == '\0' ? ' ' : c;
    if (cmdline.find(text) != std::string::npos && cmdline.find("postgres_tests") == std::string::npos) found.push_back(name + ": " + cmdline);
  }
  return found;
}

std::string bytes_of(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(ResultsCommands, ListShowExportAndStatsSayTheSameOfEitherBackend) {
  TestDatabase db;
  const auto dir = scratch();
  const std::string lite = (dir / "station.db").string();
  ldvrig::testing::FleetOptions o;
  o.stations = 2;
  o.runs_per_station = 8;
  o.first_failure_share = 0.25;
  ldvrig::testing::write_fleet(*rig::open_sqlite_store(lite), o);
  ldvrig::testing::write_fleet(*rig::open_postgres_store(db.uri()), o);
  const std::string pg = "'" + db.uri() + "'";
  const auto same = [&](const std::string& command) {
    const Result a = run_ldvrig(command + " --db " + lite, dir), b = run_ldvrig(command + " --db " + pg, dir);
    EXPECT_EQ(a.exit_code, 0) << command << a.err;
    EXPECT_EQ(b.exit_code, 0) << command << b.err;
    EXPECT_EQ(a.out, b.out) << command;
    EXPECT_GT(a.out.size(), 100u) << command;
  };
  same("results list --json");
  same("results list --json --station-id ST-02 --outcome FAIL");
  same("results export --format csv");
  same("results stats --json");
  same("results stats --json --since 2026-11-02T01:00 --kind fat");
  const std::string id = nlohmann::json::parse(run_ldvrig("results list --json --db " + lite, dir).out)[3]["id"];
  same("results show --json " + id);
}

// libpq's own ways of naming a database and its password work through ldvrig: a service file and a
// password file, with no password on the command line.
TEST(ResultsCommands, AServiceNameAndAPasswordFileWork) {
  TestDatabase db;
  rig::open_postgres_store(db.uri());
  Sql admin(db.uri());
  const std::string role = make_station_role(admin, "svc_" + db.name().substr(2, 12), "from-the-pass-file");
  const auto dir = scratch();
  std::ofstream(dir / "pg_service.conf") << "[factory]\nhost=" << pg_host() << "\ndbname=" << db.name() << "\nuser=" << role << "\n";
  std::ofstream(dir / "pgpass") << "*:*:*:" << role << ":from-the-pass-file\n";
  std::filesystem::permissions(dir / "pgpass", std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  const std::string env = "PGSERVICEFILE=" + (dir / "pg_service.conf").string() + " PGPASSFILE=" + (dir / "pgpass").string() + " ";
  const Result ok = run_ldvrig("results list --db service=factory", dir, env);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_THAT(ok.out, HasSubstr("0 runs"));
  std::ofstream(dir / "pgpass") << "*:*:*:" << role << ":a-wrong-one\n";
  const Result refused = run_ldvrig("results list --db service=factory", dir, env);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("password authentication failed for user \"" + role + "\""));
}

TEST(ResultsSync, AKilledSyncAndAServerStoppedHalfWayLoseNothingAndTheNextSyncCompletes) {
  const auto dir = scratch();
  // A cluster of this test's own, to stop.
  const std::string cluster = "/tmp/ldvrig-pgstop-" + std::to_string(getpid());
  const std::string script = std::string(LDVRIG_WITH_POSTGRES) + " ";
  ASSERT_EQ(std::system((script + "start " + cluster).c_str()), 0);
  struct Destroy {
    std::string command;
    ~Destroy() { (void)std::system(command.c_str()); }
  } destroy{script + "destroy " + cluster};
  const std::string uri = pg_uri("postgres", "ldvrig_admin", "", cluster);
  const std::string local = (dir / "station.db").string();
  ldvrig::testing::FleetOptions o;
  o.stations = 1;
  const std::vector<std::string> ids = ldvrig::testing::write_station_runs(*rig::open_sqlite_store(local), o, 0, 1500);
  rig::open_postgres_store(uri);  // migrated, so that the count below can be read from the start

  const auto uploaded = [&] { return std::stoi(Sql(uri).value("SELECT COUNT(*) FROM run_ends")); };
  // First the sync is killed (SIGKILL: no chance to tidy up), then the next one has its server stopped under it.
  Direct killed({"-q", "results", "sync", "--db", local, "--to", uri}, dir);
  ASSERT_TRUE(eventually([&] { return uploaded() >= 10; }, std::chrono::seconds(60)));
  kill(killed.pid, SIGKILL);
  killed.wait_exit();
  const int after_kill = uploaded();
  EXPECT_EQ(Sql(uri).value("SELECT COUNT(*) FROM runs"), std::to_string(after_kill));  // no run without its end
  Direct sync({"-q", "results", "sync", "--db", local, "--to", uri}, dir);
  ASSERT_TRUE(eventually([&] { return uploaded() >= after_kill + 20; }, std::chrono::seconds(60)));
  ASSERT_EQ(std::system((script + "stop " + cluster).c_str()), 0);
  EXPECT_EQ(sync.wait_exit(), 2);
  const std::string err = slurp(dir / "err.txt");
  EXPECT_THAT(err, HasSubstr("ldvrig: error: "));
  EXPECT_THAT(err, ::testing::ContainsRegex("the sync stopped after uploading [0-9]+ runs: each run is uploaded whole or not at all; run the sync again"));

  ASSERT_EQ(std::system((script + "start " + cluster).c_str()), 0);
  Sql server(uri);
  const int before = std::stoi(server.value("SELECT COUNT(*) FROM runs"));
  EXPECT_GE(before, 20);
  EXPECT_LT(before, 1500) << "the sync had finished before the server stopped: nothing was tested";
  EXPECT_EQ(server.value("SELECT COUNT(*) FROM runs r LEFT JOIN run_ends e ON e.run_id = r.id WHERE e.run_id IS NULL"), "0");
  const Result again = run_ldvrig("-q results sync --json --db " + local + " --to '" + uri + "'", dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const nlohmann::json j = nlohmann::json::parse(again.out);
  EXPECT_EQ(j["uploaded"].get<int>() + j["already_there"].get<int>() + j["synced_before"].get<int>(), 1500);
  EXPECT_EQ(server.value("SELECT COUNT(*) FROM runs"), "1500");
  EXPECT_EQ(server.value("SELECT COUNT(DISTINCT run_id) FROM run_ends"), "1500");
  EXPECT_EQ(server.value("SELECT COUNT(*) FROM phases"), std::to_string(1500 * ldvrig::testing::fat_phase_count()));
  EXPECT_EQ(server.value("SELECT COUNT(*) FROM measurements"), std::to_string(1500 * ldvrig::testing::fat_measurement_count()));
  const Result list = run_ldvrig("results list --db " + local, dir);
  EXPECT_THAT(list.out, HasSubstr("1500 runs; 0 finished runs of a real bench not yet synced"));
}

const std::string kPlan = std::string(LDVRIG_TEST_PLANS_DIR) + "/fat-quick.toml";

TEST(ProcedureSync, WithTheSharedDatabaseUnreachableTheFatStillRecordsLocally) {
  TestDatabase db;
  const auto dir = scratch();
  const std::string local = (dir / "station.db").string();
  const std::string unreachable = "postgresql://station@127.0.0.1:1/results?connect_timeout=5";  // refused: nothing listens on port 1
  Direct fat({"-q", "fat", "--sim", "--plan", kPlan, "--out", (dir / "fat").string(), "--db", local, "--shared-db", unreachable}, dir);
  ASSERT_EQ(fat.wait_exit(), 0) << slurp(dir / "out.txt") << slurp(dir / "err.txt");
  EXPECT_THAT(slurp(dir / "out.txt"), HasSubstr("FAT: PASS"));
  EXPECT_THAT(slurp(dir / "err.txt"), HasSubstr("warning: the run is kept in " + local + " but not synced to the shared database"));
  const Result list = run_ldvrig("results list --db " + local, dir);
  EXPECT_THAT(list.out, ::testing::ContainsRegex("fat-LDV-SIM-0001-[0-9a-f-]+ +fat +LDV-SIM-0001 +1 +sim +simulated "));
  // A simulated bench's run is the product of no factory: sync leaves it out unless asked.
  Result sync = run_ldvrig("-q results sync --db " + local + " --to '" + db.uri() + "'", dir);
  EXPECT_EQ(sync.exit_code, 0) << sync.err;
  EXPECT_THAT(sync.out, HasSubstr(": 0 uploaded, 0 already there, 0 synced before; 1 of a simulated bench left out (--include-simulated uploads them)"));
  sync = run_ldvrig("-q results sync --include-simulated --db " + local + " --to '" + db.uri() + "'", dir);
  EXPECT_EQ(sync.exit_code, 0) << sync.err;
  EXPECT_THAT(sync.out, HasSubstr(": 1 uploaded, 0 already there, 0 synced before"));
  EXPECT_EQ(Sql(db.uri()).value("SELECT COUNT(*) FROM runs WHERE simulated"), "1");
  EXPECT_THAT(run_ldvrig("results list --db " + local, dir).out, ::testing::ContainsRegex("simulated +[0-9TZ:-]+ +PASS +yes"));
}

TEST(ProcedureSync, AFatIsSyncedToTheSharedDatabaseAndItsPasswordShowsNowhere) {
  TestDatabase db;
  rig::open_postgres_store(db.uri());  // the owner migrates it
  Sql admin(db.uri());
  const std::string password = "Pw-" + std::to_string(getpid()) + "-not-for-eyes";
  const std::string role = make_station_role(admin, "fat_" + db.name().substr(2, 12), password);
  const auto dir = scratch();
  const std::string local = (dir / "station.db").string();
  const std::string shared = db.uri(role, password);
  Direct fat({"fat", "--sim", "--plan", kPlan, "--out", (dir / "fat").string(), "--db", local, "--shared-db", shared, "--include-simulated",
              "--operator", "op"},
             dir);
  // Between its exec and its first instructions a process shows the argv it was given (docs/results.md
  // says so, and to use a password file): ldvrig must have hidden the password soon after it started.
  EXPECT_TRUE(eventually([&] {
    const std::string cmdline = slurp("/proc/" + std::to_string(fat.pid) + "/cmdline");  // the test's own until the exec
    return cmdline.find(std::string("fat\0--sim", 9)) != std::string::npos && cmdline.find(password) == std::string::npos;
  }));
  std::set<std::string> seen;  // what ps shows from then on, of ldvrig and the run of it under umockdev-wrapper
  while (waitpid(fat.pid, nullptr, WNOHANG) == 0) {
    for (const std::string& line : command_lines_holding(password)) seen.insert(line);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(seen.empty()) << *seen.begin();
  const std::string out = slurp(dir / "out.txt"), err = slurp(dir / "err.txt");
  EXPECT_THAT(out, HasSubstr("FAT: PASS")) << err;
  EXPECT_THAT(out, HasSubstr("synced:   postgresql://" + role + "@/" + db.name()));
  EXPECT_THAT(out, HasSubstr("(1 run uploaded)"));
  EXPECT_EQ(admin.value("SELECT COUNT(*) FROM run_ends WHERE outcome = 'PASS'"), "1");
  for (const std::filesystem::path& file : {dir / "out.txt", dir / "err.txt", dir / "fat" / "record.json", dir / "fat" / "report.html",
                                            dir / "fat" / "calib.json", std::filesystem::path(local), std::filesystem::path(local + "-wal")})
    EXPECT_THAT(bytes_of(file), Not(HasSubstr(password))) << file;
  const nlohmann::json record = json_at(dir / "fat" / "record.json");
  EXPECT_THAT(record["command_line"].get<std::string>(), HasSubstr("--shared-db postgresql://" + role + "@/"));
  // The server's own log of the connection holds no password either.
  EXPECT_THAT(admin.value("SELECT string_agg(target, ' ') FROM sync_log"), Not(HasSubstr(password)));
}

}  // namespace
}  // namespace ldvrig::test
