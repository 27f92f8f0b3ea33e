#pragma once
// A simulated drive in a temp folder for the tests of real-drive defects: the short scenario of
// seed 4 by default, calibrated or dead-reckoned as a test asks.
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "ldvrig/nav/simulator/drive_simulator.hpp"
#include "ldvrig/nav/velocity_aided/ldv_calibration.hpp"
#include "test_util.hpp"

namespace ldvrig::test {

// The short scenario (120 s standing, 10 min driving) with an LDV far from its design.
inline nav::ScenarioConfig short_drive() {
  constexpr double kDeg = std::numbers::pi / 180.0;
  nav::ScenarioConfig c = nav::scenario_defaults("short");
  c.seed = 4;
  c.ldv.truth = {0.8 * kDeg, 0.5 * kDeg, -0.9 * kDeg, 0.0};
  return c;
}

struct SimulatedDrive {
  TempDir dir;
  nav::ScenarioConfig config;

  explicit SimulatedDrive(const nav::ScenarioConfig& c = short_drive()) : config(c) {
    nav::DriveWriter w(dir.path());
    nav::simulate_drive(c, w);
    w.close();
  }
  // The run as drive.json would give it: static period, IMU rate, antenna.
  nav::NavRunOptions run() const {
    nav::NavRunOptions o;
    o.static_s = config.static_s;
    o.imu_rate_hz = config.imu_hz;
    o.gnss_antenna_b = config.gnss.antenna_b;
    return o;
  }
  nav::CalibrationResult calibrate(const nav::CalibrationOptions& o = {}) const { return calibrate(o, run()); }
  nav::CalibrationResult calibrate(const nav::CalibrationOptions& o, const nav::NavRunOptions& run_options) const {
    auto result = std::make_shared<nav::CalibrationResult>();
    nav::run_navigation(dir.path(), run_options, nav::ldv_calibration_navigator(dir.path(), o, result));
    return *result;
  }
};

// The largest error of the three angles against the truth, in the calibration's sigmas.
inline double worst_error_in_sigmas(const nav::CalibrationResult& r, const nav::LdvErrors& t) {
  return std::max({std::abs(r.ldv.phi_mz - t.phi_mz) / r.sigma_ldv.x(), std::abs(r.ldv.dtheta1 - t.dtheta1) / r.sigma_ldv.y(),
                   std::abs(r.ldv.dtheta2 - t.dtheta2) / r.sigma_ldv.z()});
}

}  // namespace ldvrig::test
