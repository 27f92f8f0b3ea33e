// DGPS noise that is not white (Gauss-Markov, tau = 120 s, the same sigma): the innovations show
// it where the filter assumes white noise, and the filter told of it carries it as states.
#include <gtest/gtest.h>

#include "simulated_drive.hpp"

using namespace ldvrig::nav;

namespace {
using ldvrig::test::SimulatedDrive;
using ldvrig::test::worst_error_in_sigmas;

SimulatedDrive drive_with_correlated_dgps(double correlation_s) {
  ScenarioConfig c = ldvrig::test::short_drive();
  c.gnss.correlation_s = correlation_s;
  return SimulatedDrive(c);
}

CalibrationResult calibrate(const SimulatedDrive& d, double assumed_correlation_s) {
  CalibrationOptions o;
  o.gnss_correlation_s = assumed_correlation_s;
  return d.calibrate(o);
}
}  // namespace

TEST(CorrelatedDgps, WhiteNoiseLeavesWhiteInnovations) {
  const SimulatedDrive d = drive_with_correlated_dgps(0.0);
  const CalibrationResult r = calibrate(d, 0.0);
  EXPECT_GT(r.innovation_pairs, 300u);
  EXPECT_LT(std::abs(r.innovation_autocorrelation), 0.2);
}

TEST(CorrelatedDgps, CorrelatedNoiseShowsInTheInnovationsAndTheFilterToldOfItHoldsItsSigmas) {
  const SimulatedDrive d = drive_with_correlated_dgps(120.0);
  const CalibrationResult untold = calibrate(d, 0.0);
  EXPECT_GT(untold.innovation_autocorrelation, 0.5);
  const CalibrationResult told = calibrate(d, 120.0);
  EXPECT_LT(worst_error_in_sigmas(told, d.config.ldv.truth), 3.0);
  EXPECT_LT(told.innovation_autocorrelation, 0.5);
  EXPECT_GT(told.sigma_ldv.y(), untold.sigma_ldv.y());  // what the correlated noise costs
}
