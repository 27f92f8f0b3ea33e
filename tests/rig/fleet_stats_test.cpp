// The fleet's statistics and its report, from runs in a station's SQLite store: figures worked out
// by hand, and a drifting station among synthetic ones.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "ldvrig/rig/records/fleet_report.hpp"
#include "ldvrig/rig/records/fleet_stats.hpp"
#include "synthetic_fleet.hpp"

namespace ldvrig::rig {
namespace {

std::filesystem::path fresh_db(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("ldvrig-fleet-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / name);
  return dir / name;
}

RunInfo a_fat(const std::string& id, const std::string& serial, const std::string& station, const std::string& started,
              const std::string& limits_version) {
  RunInfo r = testing::fat_run_info(id, serial, station, started);
  r.limits = "ldv-acceptance " + limits_version;
  return r;
}

// One run of one measurement x (limits [low, high] of limits file VERSION).
void add_run(ResultStore& s, const RunInfo& info, double x, double low, double high) {
  const bool pass = x >= low && x <= high;
  const std::string& id = info.id;
  const std::string& started = info.started;
  s.begin_run(info);
  s.add_phase(id, {"bench_fit", pass ? PhaseOutcome::kPass : PhaseOutcome::kFail, started, started, "",
                   {{"x", "deg", "bench_fit", x, low, high, pass ? MeasurementOutcome::kPass : MeasurementOutcome::kFail}}});
  s.end_run(id, pass ? TestOutcome::kPass : TestOutcome::kFail, started, "");
}
void add_run(ResultStore& s, const std::string& id, const std::string& serial, const std::string& station, const std::string& started,
             double x, double low, double high, const std::string& version) {
  add_run(s, a_fat(id, serial, station, started, version), x, low, high);
}

TEST(FleetStats, TheFiguresAreThoseWorkedOutByHand) {
  const auto store = open_sqlite_store(fresh_db("hand.db"));
  // DUT A passes; B fails, then passes its retest; C fails twice. Values 4, 12, 5, 11, 13 of x.
  add_run(*store, "r1", "A", "ST-1", "2026-11-02T08:00:00Z", 4, 0, 10, "1.0");
  add_run(*store, "r2", "B", "ST-1", "2026-11-02T09:00:00Z", 12, 0, 10, "1.0");
  add_run(*store, "r3", "B", "ST-2", "2026-11-02T10:00:00Z", 5, 0, 10, "1.0");
  add_run(*store, "r4", "C", "ST-2", "2026-11-02T11:00:00Z", 11, 0, 10, "1.0");
  add_run(*store, "r5", "C", "ST-2", "2026-11-02T12:00:00Z", 13, 0, 14, "1.1");  // judged by new limits, and passes
  store->begin_run(a_fat("r6", "D", "ST-1", "2026-11-02T13:00:00Z", "1.1"));  // unfinished
  const std::vector<FleetRun> runs = load_fleet(*store, {});
  ASSERT_EQ(runs.size(), 5u);
  const FleetStats s = fleet_stats(runs);
  ASSERT_EQ(s.measurements.size(), 1u);
  const MeasurementStats& x = s.measurements[0];
  EXPECT_EQ(x.count, 5u);
  EXPECT_DOUBLE_EQ(x.mean, 9.0);
  const double sd = std::sqrt((25 + 9 + 16 + 4 + 16) / 4.0);
  EXPECT_NEAR(x.sd, sd, 1e-12);
  EXPECT_EQ(x.min, 4);
  EXPECT_EQ(x.max, 13);
  EXPECT_EQ(x.low, 0);  // the latest run's limits are those in force
  EXPECT_EQ(x.high, 14);
  EXPECT_FALSE(x.cpk);  // three first attempts (A, B, C): too few for a capability
  EXPECT_EQ(x.capability_count, 3u);
  EXPECT_EQ(capability_text(x), "n < 30");
  EXPECT_TRUE(x.limits_differ);
  EXPECT_EQ(x.limits_versions, (std::map<std::string, std::size_t>{{"ldv-acceptance 1.0", 4}, {"ldv-acceptance 1.1", 1}}));

  const auto yield = [&](const std::string& by, const std::string& key) {
    for (const YieldRow& y : s.yields)
      if (y.by == by && y.key == key) return y;
    ADD_FAILURE() << "no yield row " << by << " " << key;
    return YieldRow{};
  };
  const YieldRow all = yield("all", "all");
  EXPECT_EQ(all.runs, 5u);
  EXPECT_EQ(all.duts, 3u);
  EXPECT_EQ(all.first_attempts, 3u);
  EXPECT_EQ(all.first_pass, 1u);  // A
  EXPECT_EQ(all.final_pass, 3u);  // A, B after its retest, C under the new limits
  EXPECT_EQ(all.retests, 2u);     // B's and C's second runs (no attempt stored: their order)
  const YieldRow st2 = yield("station", "ST-2");  // B's retest, C's first attempt (failed) and its retest
  EXPECT_EQ(st2.duts, 2u);
  EXPECT_EQ(st2.first_attempts, 1u);
  EXPECT_EQ(st2.first_pass, 0u);
  EXPECT_EQ(st2.final_pass, 2u);
  EXPECT_EQ(st2.retests, 2u);
  const YieldRow old_limits = yield("limits", "ldv-acceptance 1.0");
  EXPECT_EQ(old_limits.duts, 3u);
  EXPECT_EQ(old_limits.final_pass, 2u);  // C's last run under 1.0 failed

  ASSERT_EQ(s.failures.size(), 2u);
  EXPECT_EQ(s.failures[0].run.info.id, "r2");
  ASSERT_EQ(s.failures[0].failed.size(), 1u);
  EXPECT_EQ(s.failures[0].failed[0].name, "x");
  EXPECT_EQ(s.failures[0].failed[0].value, 12);
  EXPECT_EQ(s.failures[1].run.info.id, "r4");
}

// Retests: the attempts the store numbers (an ABORTED run is no attempt: the next run is the same
// one), first-pass yield, final yield and retest rate with ABORTED runs left out and ERROR counted
// as not passed, per station and per procedure, against figures worked out by hand.
TEST(FleetStats, RetestsFirstPassAndFinalYieldAreThoseWorkedOutByHand) {
  const auto store = open_sqlite_store(fresh_db("retests.db"));
  const auto run = [&](const std::string& id, const std::string& serial, const std::string& station, const std::string& started,
                       TestOutcome outcome, const std::string& kind = "fat") {
    RunInfo info = a_fat(id, serial, station, started, "1.0");
    info.kind = kind;
    info.attempt = store->next_attempt(serial, kind);  // as a TestRun numbers it
    store->begin_run(info);
    store->end_run(id, outcome, started, "");
    return info.attempt;
  };
  EXPECT_EQ(run("r1", "E", "ST-1", "2026-11-03T08:00:00Z", TestOutcome::kAborted), 1);
  EXPECT_EQ(run("r2", "E", "ST-1", "2026-11-03T09:00:00Z", TestOutcome::kFail), 1);  // the aborted run was no attempt
  EXPECT_EQ(run("r3", "E", "ST-1", "2026-11-03T10:00:00Z", TestOutcome::kPass), 2);
  EXPECT_EQ(run("r4", "F", "ST-1", "2026-11-03T11:00:00Z", TestOutcome::kError), 1);
  EXPECT_EQ(run("r5", "F", "ST-2", "2026-11-03T12:00:00Z", TestOutcome::kPass), 2);
  EXPECT_EQ(run("r6", "G", "ST-1", "2026-11-03T13:00:00Z", TestOutcome::kPass), 1);
  EXPECT_EQ(run("r7", "G", "ST-1", "2026-11-03T14:00:00Z", TestOutcome::kPass, "checkout"), 1);  // another procedure: its own count
  std::vector<int> stored;
  for (const RunSummary& r : store->runs({})) stored.push_back(r.info.attempt);
  EXPECT_EQ(stored, (std::vector<int>{1, 1, 2, 1, 2, 1, 1}));

  const FleetStats s = fleet_stats(load_fleet(*store, {}));
  const auto yield = [&](const std::string& by, const std::string& key, const std::string& kind) {
    for (const YieldRow& y : s.yields)
      if (y.by == by && y.key == key && y.kind == kind) return y;
    ADD_FAILURE() << "no yield row " << by << " " << key << " " << kind;
    return YieldRow{};
  };
  // FAT, all: judged runs r2..r6 (r1 aborted); E, F, G; first attempts r2 FAIL, r4 ERROR, r6 PASS;
  // last runs r3 PASS, r5 PASS, r6 PASS; retests r3 and r5.
  const YieldRow all = yield("all", "all", "fat");
  EXPECT_EQ(all.runs, 5u);
  EXPECT_EQ(all.aborted, 1u);
  EXPECT_EQ(all.duts, 3u);
  EXPECT_EQ(all.first_attempts, 3u);
  EXPECT_EQ(all.first_pass, 1u);
  EXPECT_NEAR(all.first_pass_yield(), 1.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(all.final_yield(), 1.0);
  EXPECT_DOUBLE_EQ(all.retest_rate(), 2.0 / 5.0);
  // ST-1: r2, r3, r4, r6; F's last run there is its ERROR.
  const YieldRow st1 = yield("station", "ST-1", "fat");
  EXPECT_EQ(st1.runs, 4u);
  EXPECT_EQ(st1.aborted, 1u);
  EXPECT_EQ(st1.first_pass, 1u);
  EXPECT_EQ(st1.final_pass, 2u);
  EXPECT_DOUBLE_EQ(st1.final_yield(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(st1.retest_rate(), 1.0 / 4.0);
  // ST-2: only F's retest, so no first attempt to judge a first-pass yield by.
  const YieldRow st2 = yield("station", "ST-2", "fat");
  EXPECT_EQ(st2.runs, 1u);
  EXPECT_EQ(st2.first_attempts, 0u);
  EXPECT_EQ(st2.final_pass, 1u);
  EXPECT_DOUBLE_EQ(st2.retest_rate(), 1.0);
  const YieldRow checkout = yield("all", "all", "checkout");
  EXPECT_EQ(checkout.runs, 1u);
  EXPECT_EQ(checkout.first_pass, 1u);
  EXPECT_EQ(checkout.retests, 0u);
}

// Capability from 30 first attempts of finished runs: a retest, an ERROR run and an unfinished one
// leave it as it was, and its interval is Bissell's.
TEST(FleetStats, CpkComesFromThirtyFirstAttemptsOfFinishedRunsWithItsInterval) {
  const auto store = open_sqlite_store(fresh_db("cpk.db"));
  std::vector<double> first;
  for (int i = 0; i < 30; ++i) {
    const double x = 4.0 + 0.1 * (i % 7) + 0.05 * (i % 3);
    first.push_back(x);
    add_run(*store, "r" + std::to_string(i), "DUT-" + std::to_string(i), "ST-1", fmt::format("2026-11-02T08:{:02d}:00Z", i), x, 0, 10, "1.0");
  }
  add_run(*store, "retest", "DUT-3", "ST-1", "2026-11-02T09:00:00Z", 9.9, 0, 10, "1.0");  // a second attempt
  store->begin_run(a_fat("err", "DUT-99", "ST-1", "2026-11-02T09:10:00Z", "1.0"));
  store->add_phase("err", {"bench_fit", PhaseOutcome::kError, "2026-11-02T09:10:00Z", "2026-11-02T09:10:00Z", "lost",
                           {{"x", "deg", "bench_fit", 0.5, 0, 10, MeasurementOutcome::kPass}}});
  store->end_run("err", TestOutcome::kError, "2026-11-02T09:11:00Z", "lost");
  const MeasurementStats x = fleet_stats(load_fleet(*store, {})).measurements.at(0);
  EXPECT_EQ(x.count, 32u);  // every finished run's value
  EXPECT_EQ(x.capability_count, 30u);
  double mean = 0, ss = 0;
  for (double v : first) mean += v / 30.0;
  for (double v : first) ss += (v - mean) * (v - mean);
  const double sd = std::sqrt(ss / 29.0), cpk = mean / (3 * sd);  // the low side is the nearer
  ASSERT_TRUE(x.cpk);
  EXPECT_NEAR(*x.cpk, cpk, 1e-12);
  const double half = 1.96 * std::sqrt(1.0 / (9 * 30.0) + cpk * cpk / (2 * 29.0));
  EXPECT_NEAR(*x.cpk_low, cpk - half, 1e-12);
  EXPECT_NEAR(*x.cpk_high, cpk + half, 1e-12);
  EXPECT_EQ(capability_text(x), fmt::format("{:.2f} [{:.2f}, {:.2f}]", cpk, cpk - half, cpk + half));
}

TEST(FleetStats, AMeasurementWithoutSpreadOrLimitsHasNoCpk) {
  const auto store = open_sqlite_store(fresh_db("nocpk.db"));
  add_run(*store, "r1", "A", "ST-1", "2026-11-02T08:00:00Z", 5, 0, 10, "1.0");
  add_run(*store, "r2", "B", "ST-1", "2026-11-02T09:00:00Z", 5, 0, 10, "1.0");
  EXPECT_FALSE(fleet_stats(load_fleet(*store, {})).measurements.at(0).cpk);
}

// Over ten fleets of four stations: the drifting station is named in dtheta1 in each, and no
// station is named in any key measurement of fleets without a drift.
TEST(FleetReport, ADriftingStationStandsApartAndNoOtherStationDoes) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    for (const int drifting : {2, -1}) {
      const auto store = open_sqlite_store(fresh_db("fleet-" + std::to_string(seed) + std::to_string(drifting) + ".db"));
      testing::FleetOptions o;
      o.seed = seed;
      o.drifting_station = drifting;
      testing::write_fleet(*store, o);
      const std::vector<FleetRun> runs = load_fleet(*store, {});
      for (const std::string& key : fleet_key_measurements())
        for (const StationComparison& c : compare_stations(runs, key)) {
          const bool drifter = key == "dtheta1_deg" && c.station == testing::station_name(2) && drifting == 2;
          EXPECT_EQ(c.stands_apart(), drifter) << "seed " << seed << " " << key << " " << c.station << " offset z " << c.offset_z
                                               << " trend z " << c.trend_z;
        }
    }
  }
}

// An edited plan or limits file that kept its name and version is a group of its own, told apart
// by its hash; a simulated bench's runs are left out when the filter asks for real benches only.
TEST(FleetStats, StatsGroupByThePlansAndLimitsHashesAndLeaveSimulatedRunsOutWhenAsked) {
  const auto store = open_sqlite_store(fresh_db("hashes.db"));
  RunInfo original = a_fat("r1", "A", "ST-1", "2026-11-02T08:00:00Z", "1.0");
  original.plan_sha256 = std::string(64, '1');
  original.limits_sha256 = std::string(64, '2');
  RunInfo edited = a_fat("r2", "B", "ST-1", "2026-11-02T09:00:00Z", "1.0");
  edited.plan_sha256 = std::string(64, '3');  // same name and version, other content
  edited.limits_sha256 = std::string(64, '4');
  RunInfo simulated = a_fat("r3", "C", "sim", "2026-11-02T10:00:00Z", "1.0");
  simulated.simulated = true;
  add_run(*store, original, 4, 0, 10);
  add_run(*store, edited, 12, 0, 10);
  add_run(*store, simulated, 5, 0, 10);

  const std::vector<RunSummary> all = store->runs({});
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[1].info.plan_sha256, edited.plan_sha256);  // as stored
  EXPECT_EQ(all[1].info.limits_sha256, edited.limits_sha256);
  EXPECT_FALSE(all[1].info.simulated);
  EXPECT_TRUE(all[2].info.simulated);

  RunFilter real;
  real.simulated = false;
  const FleetStats s = fleet_stats(load_fleet(*store, real));
  EXPECT_EQ(s.runs, 2u);
  std::vector<std::string> plans, limits;
  for (const YieldRow& y : s.yields) {
    if (y.by == "plan") plans.push_back(y.key);
    if (y.by == "limits") limits.push_back(y.key);
  }
  EXPECT_EQ(plans, (std::vector<std::string>{"fat 1.2 (sha256 111111111111)", "fat 1.2 (sha256 333333333333)"}));
  EXPECT_EQ(limits, (std::vector<std::string>{"ldv-acceptance 1.0 (sha256 222222222222)", "ldv-acceptance 1.0 (sha256 444444444444)"}));
  EXPECT_EQ(s.measurements.at(0).limits_versions,
            (std::map<std::string, std::size_t>{{"ldv-acceptance 1.0 (sha256 222222222222)", 1}, {"ldv-acceptance 1.0 (sha256 444444444444)", 1}}));

  RunFilter sim_only;
  sim_only.simulated = true;
  ASSERT_EQ(store->runs(sim_only).size(), 1u);
  EXPECT_EQ(store->runs(sim_only)[0].info.id, "r3");
}

}  // namespace
}  // namespace ldvrig::rig
