// The GNSS antenna away from the IMU, and an IMU ahead of the vehicle's no-slip point: each
// costs nothing where the navigation is told, and shows where it is not.
#include <gtest/gtest.h>

#include "ldvrig/nav/velocity_aided/dead_reckoning.hpp"
#include "simulated_drive.hpp"

using namespace ldvrig::nav;

namespace {
using ldvrig::test::short_drive;
using ldvrig::test::SimulatedDrive;
using ldvrig::test::worst_error_in_sigmas;
const Vec3 kAntenna(0.0, 1.0, 1.2);     // 1 m forward, 1.2 m up
const Vec3 kRearAxle(0.0, -1.5, -0.3);  // the IMU 1.5 m ahead of the rear axle

// The calibration told the antenna is at antenna (or, with estimate, starting from there).
CalibrationResult calibrate(const SimulatedDrive& d, const Vec3& antenna, bool estimate = false) {
  CalibrationOptions o;
  o.gnss_antenna_b = antenna;
  o.estimate_antenna = estimate;
  NavRunOptions run = d.run();
  run.gnss_antenna_b = antenna;
  return d.calibrate(o, run);
}

double dead_reckoning_error_m(const SimulatedDrive& d, const Vec3& no_slip) {
  LdvInstallation ldv;
  ldv.errors = d.config.ldv.truth;
  ldv.lever_arm_b = d.config.ldv.lever_arm_b;
  ldv.no_slip_point_b = no_slip;
  return run_navigation(d.dir.path(), d.run(), dead_reckoning_navigator(d.dir.path(), ldv)).vs_truth->max_horizontal_m;
}
}  // namespace

TEST(LeverArms, AnAntennaWhereTheFilterKnowsItCostsNothing) {
  const SimulatedDrive plain;
  ScenarioConfig c = short_drive();
  c.gnss.antenna_b = kAntenna;
  const SimulatedDrive offset(c);
  const CalibrationResult a = plain.calibrate(), b = calibrate(offset, kAntenna);
  EXPECT_LE(b.rejected_fixes, a.rejected_fixes + 2);
  EXPECT_LT(worst_error_in_sigmas(b, c.ldv.truth), 3.0);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.sigma_ldv[k], a.sigma_ldv[k], 0.1 * a.sigma_ldv[k]) << k;
  // Untold, the fixes are a metre from where the filter expects them, and most are refused.
  const CalibrationResult untold = calibrate(offset, Vec3::Zero());
  EXPECT_GT(untold.rejected_fixes + untold.ldv_rows_rejected, 100u);
}

TEST(LeverArms, AnAntennaNotGivenIsEstimated) {
  ScenarioConfig c = short_drive();
  c.gnss.antenna_b = kAntenna;
  const SimulatedDrive d(c);
  const CalibrationResult r = calibrate(d, Vec3::Zero(), true);
  EXPECT_LT(worst_error_in_sigmas(r, c.ldv.truth), 3.0);
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(r.gnss_antenna_b[k] - kAntenna[k]), 3.0 * r.sigma_gnss_antenna[k]) << k;
  // Across and along the vehicle the turns show it; its height only as the body tilts, and the
  // filter says so rather than taking the prior's zero for known.
  EXPECT_LT(r.sigma_gnss_antenna.head<2>().maxCoeff(), 0.1);
  EXPECT_GT(r.sigma_gnss_antenna.z(), 0.1);
}

TEST(LeverArms, AnImuAheadOfTheRearAxleSlipsInTurnsAndTheNoSlipPointTakesItOut) {
  ScenarioConfig c = short_drive();
  c.no_slip_point_b = kRearAxle;
  const SimulatedDrive ahead(c), plain;
  const double reference = dead_reckoning_error_m(plain, Vec3::Zero());
  const double told = dead_reckoning_error_m(ahead, kRearAxle), untold = dead_reckoning_error_m(ahead, Vec3::Zero());
  EXPECT_LT(told, 1.1 * reference + 0.01);
  EXPECT_GT(untold, 3.0 * told);
  // And the calibration, told, as on the plain drive.
  CalibrationOptions o;
  o.no_slip_point_b = kRearAxle;
  const CalibrationResult r = ahead.calibrate(o);
  EXPECT_LT(worst_error_in_sigmas(r, c.ldv.truth), 3.0);
}

// Error-free, with the LDV away from the IMU and the IMU ahead of the axle: a point on the vehicle
// moves over the ground with the body's rate relative to n. Taken from the gyros' own rate, the
// Earth's (3.4e-5 rad/s about the vertical here) moved the rear axle's lateral speed by 5e-5 m/s
// and DR by 20 mm in the ten minutes; now 3 mm are left (the epoch's mean rate is 5 ms older than
// the sample's), against 2e-5 m without lever arms.
TEST(LeverArms, OnErrorFreeSensorsTheLeverArmsTurnWithTheRateOverTheGround) {
  ScenarioConfig c = short_drive();
  make_error_free(c);
  const double plain = dead_reckoning_error_m(SimulatedDrive(c), Vec3::Zero());
  c.no_slip_point_b = kRearAxle;
  c.ldv.lever_arm_b = Vec3(0.3, 1.2, -0.5);
  const double both = dead_reckoning_error_m(SimulatedDrive(c), kRearAxle);
  EXPECT_LT(plain, 1e-4);
  EXPECT_LT(both, 0.008);
}
