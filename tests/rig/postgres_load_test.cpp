// Load: eight stations put 250 FAT-sized runs each into one PostgreSQL at once, four writing to it
// directly (a transaction per phase, as a procedure does) and four writing to their own SQLite and
// syncing every 25 runs. Every run must be on the server exactly once. The figures (runs per second,
// a phase's commit time) are printed, and written as JSON where LDVRIG_LOAD_FIGURES names a file;
// they are measured, not asserted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "ldvrig/rig/records/result_sync.hpp"
#include "postgres_cluster.hpp"
#include "synthetic_fleet.hpp"

namespace ldvrig::rig {
namespace {

using Clock = std::chrono::steady_clock;

// A store that times each phase's commit and forwards everything else.
class TimedStore : public ResultStore {
 public:
  explicit TimedStore(std::unique_ptr<ResultStore> inner) : inner_(std::move(inner)) {}
  int next_attempt(const std::string& serial, const std::string& kind) override { return inner_->next_attempt(serial, kind); }
  void begin_run(const RunInfo& r) override { inner_->begin_run(r); }
  void add_phase(const std::string& id, const PhaseRecord& p) override {
    const auto t0 = Clock::now();
    inner_->add_phase(id, p);
    phase_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  void end_run(const std::string& id, TestOutcome o, const std::string& ended, const std::string& why) override {
    inner_->end_run(id, o, ended, why);
  }
  std::vector<RunSummary> runs(const RunFilter& f) override { return inner_->runs(f); }
  std::vector<PhaseRecord> phases(const std::string& id) override { return inner_->phases(id); }
  bool add_finished_run(const RunSummary& r, const std::vector<PhaseRecord>& p) override { return inner_->add_finished_run(r, p); }
  void mark_synced(const std::string& id, const std::string& target) override { inner_->mark_synced(id, target); }
  std::vector<double> phase_ms;

 private:
  std::unique_ptr<ResultStore> inner_;
};

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

constexpr std::size_t kStations = 8, kRunsPerStation = 250, kSyncEvery = 25;

TEST(ResultLoad, EightStationsPutTwoHundredFiftyRunsEachIntoOneServerAndEachIsThereOnce) {
  test::TestDatabase db;
  open_postgres_store(db.uri());
  test::Sql admin(db.uri());
  const std::string password = "load-pw";
  const std::string role = test::make_station_role(admin, "load_" + db.name().substr(2, 12), password);
  const std::string shared = db.uri(role, password);
  const auto dir = std::filesystem::temp_directory_path() / ("ldvrig-load-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);

  std::mutex m;
  std::set<std::string> written;
  std::vector<double> direct_phase_ms, sync_run_ms;
  std::vector<std::string> errors;
  testing::FleetOptions o;
  o.stations = kStations;
  const auto t0 = Clock::now();
  std::vector<std::thread> stations;
  for (std::size_t s = 0; s < kStations; ++s)
    stations.emplace_back([&, s] {
      try {
        std::vector<std::string> ids;
        std::vector<double> timings, sync_timings;
        if (s < kStations / 2) {  // straight into the shared database
          TimedStore store(open_postgres_store(shared));
          ids = testing::write_station_runs(store, o, s, kRunsPerStation);
          timings = store.phase_ms;
        } else {  // offline first: its own SQLite, synced every 25 runs
          const auto local = open_sqlite_store(dir / ("station-" + std::to_string(s) + ".db"));
          for (std::size_t done = 0; done < kRunsPerStation; done += kSyncEvery) {
            testing::FleetOptions batch = o;
            batch.seed = o.seed + static_cast<unsigned>(done);  // distinct ids and serials per batch
            const auto more = testing::write_station_runs(*local, batch, s, kSyncEvery);
            ids.insert(ids.end(), more.begin(), more.end());
            const auto ts = Clock::now();
            const auto target = open_postgres_store(shared);
            SyncReport report;
            sync_results(*local, *target, "shared", false, report);
            if (report.uploaded != more.size()) throw std::runtime_error("a sync uploaded " + std::to_string(report.uploaded));
            sync_timings.push_back(std::chrono::duration<double, std::milli>(Clock::now() - ts).count() / static_cast<double>(more.size()));
          }
        }
        const std::lock_guard lock(m);
        written.insert(ids.begin(), ids.end());
        direct_phase_ms.insert(direct_phase_ms.end(), timings.begin(), timings.end());
        sync_run_ms.insert(sync_run_ms.end(), sync_timings.begin(), sync_timings.end());
      } catch (const std::exception& e) {
        const std::lock_guard lock(m);
        errors.push_back("station " + std::to_string(s) + ": " + e.what());
      }
    });
  for (auto& t : stations) t.join();
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_TRUE(errors.empty()) << errors.front();

  const std::size_t total = kStations * kRunsPerStation;
  ASSERT_EQ(written.size(), total);  // the ids the stations made are distinct
  EXPECT_EQ(admin.value("SELECT COUNT(*) FROM runs"), std::to_string(total));
  EXPECT_EQ(admin.value("SELECT COUNT(*) FROM run_ends"), std::to_string(total));
  EXPECT_EQ(admin.value("SELECT COUNT(*) FROM phases"), std::to_string(total * testing::fat_phase_count()));
  EXPECT_EQ(admin.value("SELECT COUNT(*) FROM measurements"), std::to_string(total * testing::fat_measurement_count()));
  std::set<std::string> on_server;
  for (const auto& row : admin.rows("SELECT id FROM runs")) on_server.insert(row[0]);
  EXPECT_EQ(on_server, written);

  const nlohmann::json figures{{"stations", kStations},
                               {"runs", total},
                               {"seconds", seconds},
                               {"runs_per_s", static_cast<double>(total) / seconds},
                               {"phase_commit_ms_p50", percentile(direct_phase_ms, 0.50)},
                               {"phase_commit_ms_p99", percentile(direct_phase_ms, 0.99)},
                               {"phase_commits", direct_phase_ms.size()},
                               {"sync_ms_per_run_p50", percentile(sync_run_ms, 0.50)},
                               {"sync_ms_per_run_p99", percentile(sync_run_ms, 0.99)}};
  std::printf("load: %s\n", figures.dump().c_str());
  if (const char* file = std::getenv("LDVRIG_LOAD_FIGURES")) std::ofstream(file) << figures.dump(2) << "\n";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ldvrig::rig
