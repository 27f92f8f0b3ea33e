// The calibration filter against the truth the simulator injected, on short drives.
#include "ldvrig/nav/velocity_aided/ldv_calibration.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "ldvrig/nav/drive_files/drive_io.hpp"
#include "ldvrig/nav/simulator/drive_simulator.hpp"
#include "test_util.hpp"

using namespace ldvrig::nav;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

struct Outcome {
  ScenarioConfig config;
  CalibrationResult result;
  std::size_t fixes_west_of_180 = 0, fixes_east_of_180 = 0;  // longitude above 0, below 0 (near the antimeridian)
};

Outcome calibrate_short_drive(const std::function<void(ScenarioConfig&)>& tweak, const CalibrationOptions& o = {}) {
  ldvrig::test::TempDir dir;
  Outcome out{scenario_defaults("short"), {}};
  out.config.seed = 4;
  out.config.ldv.truth = {0.8 * kDeg, 0.5 * kDeg, -0.9 * kDeg, 0.0};
  tweak(out.config);
  DriveWriter w(dir.path());
  simulate_drive(out.config, w);
  w.close();
  auto result = std::make_shared<CalibrationResult>();
  NavRunOptions run;
  run.static_s = out.config.static_s;
  run_navigation(dir.path(), run, ldv_calibration_navigator(dir.path(), o, result));
  out.result = *result;
  for (const GnssFix& f : read_all<GnssFix>(dir.path())) ++(f.pos.lon > 0.0 ? out.fixes_west_of_180 : out.fixes_east_of_180);
  return out;
}

void expect_within_3_sigma(const Outcome& o) {
  const LdvErrors& t = o.config.ldv.truth;
  const LdvErrors& e = o.result.ldv;
  EXPECT_LT(std::abs(e.phi_mz - t.phi_mz), 3.0 * o.result.sigma_ldv.x()) << "phi_mz";
  EXPECT_LT(std::abs(e.dtheta1 - t.dtheta1), 3.0 * o.result.sigma_ldv.y()) << "dtheta1";
  EXPECT_LT(std::abs(e.dtheta2 - t.dtheta2), 3.0 * o.result.sigma_ldv.z()) << "dtheta2";
  // And the sigmas mean something: a ten-minute drive pins the angles to hundredths of a degree.
  EXPECT_LT(o.result.sigma_ldv.maxCoeff(), 0.02 * kDeg);
}
}  // namespace

TEST(LdvCalibration, RecoversInjectedParametersWithinThreeSigma) {
  const Outcome o = calibrate_short_drive([](ScenarioConfig&) {});
  expect_within_3_sigma(o);
  EXPECT_EQ(o.result.rejected_fixes, 0u);
  EXPECT_GT(o.result.updates, 600u);
  // The gyro biases are estimated too, from the same drive.
  EXPECT_GT(o.result.series.size(), 600u);
}

TEST(LdvCalibration, RejectsDgpsOutliersAndStaysConsistent) {
  const Outcome o = calibrate_short_drive([](ScenarioConfig& c) { c.gnss.outlier_fraction = 0.01; });
  EXPECT_GE(o.result.rejected_fixes, 2u);
  expect_within_3_sigma(o);
}

TEST(LdvCalibration, BridgesADgpsOutage) {
  const Outcome o = calibrate_short_drive([](ScenarioConfig& c) { c.gnss.outages = {{300.0, 120.0}}; });
  EXPECT_EQ(o.result.outage_restarts, 1u);
  expect_within_3_sigma(o);
}

TEST(LdvCalibration, ADriveAcrossTheAntimeridianCalibratesAsAnyOther) {
  const Outcome here = calibrate_short_drive([](ScenarioConfig&) {});
  const Outcome there = calibrate_short_drive([](ScenarioConfig& c) { c.start.lon = -179.999 * kDeg; });
  ASSERT_GT(there.fixes_west_of_180, 100u);  // the fixes' longitudes go from -179.999 to +179.99x
  ASSERT_GT(there.fixes_east_of_180, 100u);
  EXPECT_EQ(there.result.rejected_fixes, here.result.rejected_fixes);
  EXPECT_EQ(there.result.restarts, 0u);
  // Longitude enters no physics: the same drive anywhere else gives the same calibration.
  EXPECT_NEAR(there.result.ldv.phi_mz, here.result.ldv.phi_mz, 0.01 * here.result.sigma_ldv.x());
  EXPECT_NEAR(there.result.ldv.dtheta1, here.result.ldv.dtheta1, 0.01 * here.result.sigma_ldv.y());
  EXPECT_NEAR(there.result.ldv.dtheta2, here.result.ldv.dtheta2, 0.01 * here.result.sigma_ldv.z());
}

TEST(LdvCalibration, ToleratesLdvDropouts) {
  const Outcome o = calibrate_short_drive([](ScenarioConfig& c) { c.ldv.dropout_fraction = 0.05; });
  expect_within_3_sigma(o);
}

TEST(LdvCalibration, EstimatesScaleLeverArmAndDelayWhenAsked) {
  CalibrationOptions opt;
  opt.estimate_scale = opt.estimate_lever_arm = opt.estimate_delay = true;
  const Outcome o = calibrate_short_drive(
      [](ScenarioConfig& c) {
        c.ldv.truth.scale = 0.002;
        c.ldv.lever_arm_b = Vec3(0.3, 1.5, -0.6);
        c.ldv.delay_s = 0.005;
      },
      opt);
  EXPECT_LT(std::abs(o.result.ldv.scale - 0.002), 3.0 * o.result.sigma_scale);
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(std::abs(o.result.lever_arm_b[k] - o.config.ldv.lever_arm_b[k]), 3.0 * o.result.sigma_lever_arm[k]) << k;
  EXPECT_LT(std::abs(o.result.delay_s - 0.005), 3.0 * o.result.sigma_delay_s);
  EXPECT_LT(std::abs(o.result.ldv.phi_mz - o.config.ldv.truth.phi_mz), 3.0 * o.result.sigma_ldv.x());
}

TEST(LdvCalibration, ChiSquareQuantileIsClose) {
  EXPECT_NEAR(chi_square_quantile(7, 3.0902), 24.32, 0.3);  // p = 0.999
  EXPECT_NEAR(chi_square_quantile(2, 1.6449), 5.99, 0.15);  // p = 0.95
}

TEST(LdvCalibration, SmootherCarriesTheWholeDriveBackToTheFirstUpdate) {
  // At the first update the filter knew little; smoothed back to it, the parameters are what the
  // whole drive says. For random constants in a linear model that is the final filtered value.
  CalibrationOptions opt;
  opt.smoother = true;
  const Outcome o = calibrate_short_drive([](ScenarioConfig&) {}, opt);
  ASSERT_TRUE(o.result.smoothed.has_value());
  const LdvErrors& first = o.result.series.front().ldv;
  EXPECT_GT(std::abs(first.phi_mz - o.result.ldv.phi_mz), 0.05 * kDeg);
  EXPECT_NEAR(o.result.smoothed->ldv.phi_mz, o.result.ldv.phi_mz, 1e-9);
  EXPECT_NEAR(o.result.smoothed->ldv.dtheta1, o.result.ldv.dtheta1, 1e-9);
  EXPECT_NEAR(o.result.smoothed->ldv.dtheta2, o.result.ldv.dtheta2, 1e-9);
  EXPECT_NEAR(o.result.smoothed->sigma_ldv.x(), o.result.sigma_ldv.x(), 1e-3 * o.result.sigma_ldv.x());
}
