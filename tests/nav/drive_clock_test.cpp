// A logger's clock: the drive's times are a GPS week's seconds, not seconds from 0. static_s counts
// from the first IMU sample, and the drive navigates and calibrates as the same drive from 0.
#include <gmock/gmock.h>
#include <gtest/gtest.h>


#include "ldvrig/nav/inertial/pure_ins.hpp"
#include "simulated_drive.hpp"

using namespace ldvrig::nav;

namespace {
constexpr double kWeekSeconds = 345600.0;  // Thursday 00:00 of a GPS week
}  // namespace

TEST(DriveClock, ADriveOnAGpsWeeksClockNavigatesAsTheSameDriveFromZero) {
  const ldvrig::test::SimulatedDrive plain;
  ldvrig::test::TempDir moved;
  ldvrig::test::copy_with_clock_moved(plain.dir.path(), moved.path(), kWeekSeconds);

  const NavRunResult a = run_navigation(plain.dir.path(), plain.run(), pure_ins_navigator());
  const NavRunResult b = run_navigation(moved.path(), plain.run(), pure_ins_navigator());
  EXPECT_NEAR(b.alignment.state.t - kWeekSeconds, a.alignment.state.t, 1e-6);
  EXPECT_NEAR(b.vs_truth->max_horizontal_m, a.vs_truth->max_horizontal_m, 1e-3);
  EXPECT_NEAR(b.duration_s, a.duration_s, 1e-6);

  const CalibrationResult ca = plain.calibrate();
  auto cb = std::make_shared<CalibrationResult>();
  run_navigation(moved.path(), plain.run(), ldv_calibration_navigator(moved.path(), {}, cb));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(cb->sigma_ldv[k], ca.sigma_ldv[k], 1e-3 * ca.sigma_ldv[k]) << k;
  EXPECT_NEAR(cb->ldv.phi_mz, ca.ldv.phi_mz, 0.01 * ca.sigma_ldv.x());
  EXPECT_NEAR(cb->ldv.dtheta1, ca.ldv.dtheta1, 0.01 * ca.sigma_ldv.y());
  EXPECT_NEAR(cb->ldv.dtheta2, ca.ldv.dtheta2, 0.01 * ca.sigma_ldv.z());
  EXPECT_EQ(cb->updates, ca.updates);
}

// A static period longer than the IMU's data is refused, said from the first sample's time.
TEST(DriveClock, AStaticPeriodBeyondTheDataIsRefusedFromTheFirstSample) {
  const ldvrig::test::SimulatedDrive plain;
  ldvrig::test::TempDir moved;
  ldvrig::test::copy_with_clock_moved(plain.dir.path(), moved.path(), kWeekSeconds);
  NavRunOptions o = plain.run();
  o.static_s = 5000.0;
  try {
    run_navigation(moved.path(), o, pure_ins_navigator());
    FAIL() << "a static period beyond the data was taken";
  } catch (const DriveFormatError& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("the IMU data end before the static period of 5000"));
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("from their first sample (t = 345600.01"));
  }
}
