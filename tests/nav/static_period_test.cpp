// A static period that was not: the alignment's ZUPT innovation test and the increments find
// where the vehicle began to move, and an estimated bias beyond the specification is an error.
// Simulated short drives (120 s standing) aligned over a static_s that runs into the drive.
#include <gtest/gtest.h>

#include <initializer_list>

#include "ldvrig/nav/drive_files/csv_reader.hpp"
#include "simulated_drive.hpp"

using namespace ldvrig::nav;

namespace {
using ldvrig::test::short_drive;

struct Outcome {
  NavRunResult run;
  CalibrationResult calibration;
};

class StaticPeriod : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { drive_ = new ldvrig::test::SimulatedDrive; }
  static void TearDownTestSuite() {
    delete drive_;
    drive_ = nullptr;
  }

  static Outcome calibrate(const std::filesystem::path& dir, double static_s, const AlignmentOptions& alignment = {}) {
    NavRunOptions run;
    run.static_s = static_s;
    run.alignment = alignment;
    auto result = std::make_shared<CalibrationResult>();
    Outcome o;
    o.run = run_navigation(dir, run, ldv_calibration_navigator(dir, {}, result));
    o.calibration = *result;
    return o;
  }

  static double worst_error_in_sigmas(const CalibrationResult& r) {
    return ldvrig::test::worst_error_in_sigmas(r, short_drive().ldv.truth);
  }

  // Aligning over the drive's stated static period is an error that says each of what.
  static void expect_refused(const ldvrig::test::SimulatedDrive& d, std::initializer_list<const char*> what) {
    try {
      calibrate(d.dir.path(), kStood);
      FAIL() << "aligned over a static period that was not one";
    } catch (const DriveFormatError& e) {
      for (const char* w : what) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
    }
  }

  static constexpr double kStood = 120.0;  // the short scenario's static period
  static ldvrig::test::SimulatedDrive* drive_;
};
ldvrig::test::SimulatedDrive* StaticPeriod::drive_ = nullptr;
}  // namespace

TEST_F(StaticPeriod, AStaticPeriodThatWasOneAlignsWithoutAWord) {
  const Outcome o = calibrate(drive_->dir.path(), kStood);
  EXPECT_FALSE(o.run.alignment.motion_t);
  EXPECT_LT(o.run.alignment.refused_zupts, 3u);  // p = 1e-4 each, 1200 of them
  EXPECT_LT(worst_error_in_sigmas(o.calibration), 3.0);
}

TEST_F(StaticPeriod, OneThatRanOnIntoTheDriveEndsWhereTheVehicleBeganToMove) {
  for (const double late : {2.0, 20.0}) {
    SCOPED_TRACE(late);
    const Outcome o = calibrate(drive_->dir.path(), kStood + late);
    ASSERT_TRUE(o.run.alignment.motion_t);
    EXPECT_NEAR(*o.run.alignment.motion_t, kStood, 1.0);
    EXPECT_LE(o.run.alignment.state.t, *o.run.alignment.motion_t);
    EXPECT_EQ(o.calibration.restarts, 0u);
    EXPECT_LT(worst_error_in_sigmas(o.calibration), 3.0);
    EXPECT_LT(o.run.alignment.accel_bias.cwiseAbs().maxCoeff(), 200e-6 * 9.80665);
  }
}

// The two checks stand for each other: without the innovation test the alignment takes the drive's
// first 20 s for standing still and comes out with biases thousands of times the specification's,
// which the bias check refuses; without that too, they would be taken.
TEST_F(StaticPeriod, WithoutTheZuptTestTheBiasCheckRefusesWhatTheMotionMade) {
  AlignmentOptions blind;
  blind.gate_sigma = 1e6;  // every ZUPT taken, as before the test
  try {
    calibrate(drive_->dir.path(), kStood + 20.0, blind);
    FAIL() << "took biases made by motion";
  } catch (const DriveFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("bias of"), std::string::npos) << e.what();
  }
  blind.max_bias_factor = 1e9;
  const Outcome o = calibrate(drive_->dir.path(), kStood + 20.0, blind);
  EXPECT_FALSE(o.run.alignment.motion_t);
  EXPECT_GT(o.run.alignment.accel_bias.cwiseAbs().maxCoeff(), 100.0 * 50e-6 * 9.80665);
}

TEST_F(StaticPeriod, AVehicleThatMovedTooSoonIsAnErrorThatSaysWhen) {
  ScenarioConfig c = short_drive();
  c.static_s = 60.0;  // it stood 60 s, and drive.json says 120
  expect_refused(ldvrig::test::SimulatedDrive(c),
                 {"imu.csv: the vehicle moved 59.7 s into the static period (the zero-velocity updates refused from 60.7 s on)",
                  "give the static_s it really stood for"});
}

TEST_F(StaticPeriod, AnAccelerometerBiasBeyondTheSpecificationIsAnError) {
  ScenarioConfig c = short_drive();
  c.imu.accel_bias_ug = 2000.0;  // the filters' specification says 50
  expect_refused(ldvrig::test::SimulatedDrive(c), {"an accelerometer bias of", "ug on z, beyond 500"});
}
