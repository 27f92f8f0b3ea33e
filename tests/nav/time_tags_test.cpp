// Time tags of a real logger: an IMU at 10 Hz beside a 100 Hz LDV, DGPS fixes 40 ms after the IMU's
// epochs and tagged late. Each fix is used at its own time, the LDV rotated with the attitude at its
// sample's, and dead reckoning takes every LDV sample.
#include <gtest/gtest.h>

#include "ldvrig/nav/velocity_aided/dead_reckoning.hpp"
#include "simulated_drive.hpp"

using namespace ldvrig::nav;

namespace {
using ldvrig::test::SimulatedDrive;
using ldvrig::test::worst_error_in_sigmas;

ScenarioConfig slow_imu_drive() {
  ScenarioConfig c = ldvrig::test::short_drive();
  c.imu_hz = 10.0;
  c.ldv.rate_hz = 100.0;
  c.gnss.rate_hz = 10.0;
  c.gnss.time_offset_s = 0.04;
  return c;
}
}  // namespace

TEST(TimeTags, FixesBetweenTenHertzImuEpochsAreUsedAtTheirOwnTime) {
  const SimulatedDrive d(slow_imu_drive());
  const CalibrationResult r = d.calibrate();
  EXPECT_EQ(r.restarts, 0u);
  EXPECT_LT(r.rejected_fixes, 5u);
  EXPECT_LT(r.ldv_rows_rejected, 5u);
  EXPECT_LT(worst_error_in_sigmas(r, d.config.ldv.truth), 3.0);
}

TEST(TimeTags, ALatencyGivenIsTakenOutAndOneNotGivenShows) {
  ScenarioConfig c = slow_imu_drive();
  c.gnss.latency_s = 0.08;
  const SimulatedDrive d(c);
  CalibrationOptions told;
  told.gnss_latency_s = 0.08;
  const CalibrationResult r = d.calibrate(told);
  EXPECT_LT(r.rejected_fixes, 5u);
  EXPECT_LT(worst_error_in_sigmas(r, c.ldv.truth), 3.0);
  // Untold, 80 ms at 10 m/s is 0.8 m: the fixes disagree with everything else.
  const CalibrationResult untold = d.calibrate();
  EXPECT_GT(untold.rejected_fixes + untold.ldv_rows_rejected, 50u);
}

TEST(TimeTags, DeadReckoningTakesEveryLdvSampleAtItsAttitude) {
  // The same drive with its LDV at 100 Hz and at the IMU's 10 Hz: the samples between the IMU's
  // epochs carry what the vehicle did between them, and dead reckoning is the better for them.
  const auto error = [](const SimulatedDrive& d) {
    LdvInstallation truth;
    truth.errors = d.config.ldv.truth;
    const NavRunResult r = run_navigation(d.dir.path(), d.run(), dead_reckoning_navigator(d.dir.path(), truth));
    return std::pair{r.vs_truth->max_horizontal_m, r.vs_truth->max_altitude_m};
  };
  const auto with_ldv_at = [](double hz, bool error_free) {
    ScenarioConfig c = slow_imu_drive();
    if (error_free) make_error_free(c);
    c.ldv.rate_hz = hz;
    return c;
  };
  // Error-free, the floor of DR at a 10 Hz IMU (the simulator's IMU integrates the continuous
  // motion, so the mechanization's errors are in it): 3 mm horizontally over the ten minutes with
  // either LDV; in height 0.4 mm with the 100 Hz LDV, 11 mm with the 10 Hz one, which misses the
  // road's bounce between the epochs.
  const auto [floor_fast_h, floor_fast_up] = error(SimulatedDrive(with_ldv_at(100.0, true)));
  const auto [floor_slow_h, floor_slow_up] = error(SimulatedDrive(with_ldv_at(10.0, true)));
  EXPECT_LT(floor_fast_h, 0.01);
  EXPECT_LT(floor_slow_h, 0.01);
  EXPECT_LT(floor_fast_up, 0.002);
  EXPECT_GT(floor_slow_up, 5.0 * floor_fast_up);
  // With the sensors' errors (the alignment's heading above all) a little better still: 0.96 m
  // against 0.98 m.
  const auto [fast_h, fast_up] = error(SimulatedDrive(with_ldv_at(100.0, false)));
  const auto [slow_h, slow_up] = error(SimulatedDrive(with_ldv_at(10.0, false)));
  EXPECT_LT(fast_h, slow_h) << fast_h << " m against " << slow_h << " m";
  EXPECT_LT(fast_up, slow_up);
}
