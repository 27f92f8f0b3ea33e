// The calibration's sigmas against its actual errors on whole paper drives, at a size CI can run
// (scripts/calibration_validation.py gives seeds 1-20: the RMS of error/sigma must lie in
// [0.7, 1.4] for each parameter). Over 4 seeds x 3 parameters, an honest filter's RMS of
// error/sigma lies in [0.51, 1.66] with probability 0.998 (chi-square, 12 degrees of freedom);
// the filter that counted each DGPS fix twice had 0.12. And what matters to a user: dead
// reckoning with the calibrated parameters is as good as with the true ones, and with the
// calibrated IMU biases too, better than the alignment alone allows. The same drives' odometer,
// calibrated by the same filter: its scale, pitch and heading misalignment against their truth
// (the pitch's at the drive's end, after the load change), RMS of error/sigma in the same bounds,
// and dead reckoning with it as good across the ground as with its true parameters.
#include <gtest/gtest.h>

#include <cmath>

#include "ldvrig/nav/simulator/drive_simulator.hpp"
#include "ldvrig/nav/velocity_aided/dead_reckoning.hpp"
#include "ldvrig/nav/velocity_aided/ldv_calibration.hpp"
#include "test_util.hpp"

using namespace ldvrig::nav;

TEST(CalibrationConsistency, SigmasMatchTheErrorsAndDeadReckoningMatchesTheTruthsOnPaperDrives) {
  double sum_sq = 0.0, odometer_sum_sq = 0.0;
  int n = 0, odometer_n = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    ldvrig::test::TempDir dir;
    ScenarioConfig c = scenario_defaults("paper");
    c.seed = seed;
    DriveWriter w(dir.path());
    const SimulationSummary summary = simulate_drive(c, w);
    w.close();
    auto cal = std::make_shared<CalibrationResult>();
    run_navigation(dir.path(), NavRunOptions{}, ldv_calibration_navigator(dir.path(), CalibrationOptions{}, cal));
    const double errors[] = {cal->ldv.phi_mz - c.ldv.truth.phi_mz, cal->ldv.dtheta1 - c.ldv.truth.dtheta1,
                             cal->ldv.dtheta2 - c.ldv.truth.dtheta2};
    for (int k = 0; k < 3; ++k) {
      const double z = errors[k] / cal->sigma_ldv[k];
      EXPECT_LT(std::abs(z), 3.5) << "seed " << seed << " parameter " << k;
      sum_sq += z * z;
      ++n;
    }
    LdvInstallation calibrated, truth;
    calibrated.errors = cal->ldv;
    truth.errors = c.ldv.truth;
    const NavRunResult with_cal = run_navigation(dir.path(), NavRunOptions{}, dead_reckoning_navigator(dir.path(), calibrated));
    const NavRunResult with_truth = run_navigation(dir.path(), NavRunOptions{}, dead_reckoning_navigator(dir.path(), truth));
    EXPECT_LT(with_cal.vs_truth->max_horizontal_m, with_truth.vs_truth->max_horizontal_m + 0.5) << "seed " << seed;
    EXPECT_LT(with_cal.vs_truth->max_altitude_m, with_truth.vs_truth->max_altitude_m + 0.1) << "seed " << seed;
    // Past the alignment's floor: with the IMU biases it estimated taken out first, the alignment's
    // heading and tilt carry only the angle random walk (0.0005 deg/sqrt(h): 8e-5 rad of heading
    // after 13 min, which the Earth's rate turns into tilt over the drive, about 0.3 m of height).
    NavRunOptions without_biases;
    without_biases.imu_biases = ImuBiases{cal->gyro_bias, cal->accel_bias};
    const NavRunResult past_floor = run_navigation(dir.path(), without_biases, dead_reckoning_navigator(dir.path(), calibrated));
    EXPECT_LT(past_floor.vs_truth->max_horizontal_m, 2.5) << "seed " << seed;
    EXPECT_LT(past_floor.vs_truth->max_altitude_m, 0.4) << "seed " << seed;

    CalibrationOptions odometer_options;
    odometer_options.sensor = VelocitySensor::odometer;
    auto odo = std::make_shared<CalibrationResult>();
    run_navigation(dir.path(), NavRunOptions{}, ldv_calibration_navigator(dir.path(), odometer_options, odo));
    ASSERT_TRUE(odo->odometer.has_value());
    const OdometerErrors odometer_truth{c.odometer.scale, summary.odometer_pitch_end_rad, c.ldv.truth.phi_mz};
    const OdometerEstimate& e = *odo->odometer;
    const Vec3 odometer_errors(e.errors.scale - odometer_truth.scale, e.errors.pitch - odometer_truth.pitch,
                               e.errors.heading - odometer_truth.heading);
    for (int k = 0; k < 3; ++k) {
      const double z = odometer_errors[k] / e.sigma[k];
      EXPECT_LT(std::abs(z), 3.5) << "seed " << seed << " odometer parameter " << k;
      odometer_sum_sq += z * z;
      ++odometer_n;
    }
    const OdometerInstallation odometer_calibrated{e.errors, Vec3::Zero()}, odometer_true{odometer_truth, Vec3::Zero()};
    const NavRunResult odo_cal = run_navigation(dir.path(), NavRunOptions{}, odometer_dead_reckoning_navigator(dir.path(), odometer_calibrated));
    const NavRunResult odo_true = run_navigation(dir.path(), NavRunOptions{}, odometer_dead_reckoning_navigator(dir.path(), odometer_true));
    EXPECT_LT(odo_cal.vs_truth->max_horizontal_m, odo_true.vs_truth->max_horizontal_m + 1.0) << "seed " << seed;
  }
  const double rms = std::sqrt(sum_sq / n);
  EXPECT_GT(rms, 0.51);
  EXPECT_LT(rms, 1.66);
  const double odometer_rms = std::sqrt(odometer_sum_sq / odometer_n);
  EXPECT_GT(odometer_rms, 0.51);
  EXPECT_LT(odometer_rms, 1.66);
}
