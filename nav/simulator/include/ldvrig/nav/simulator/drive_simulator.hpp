#pragma once
// Simulates a whole drive of a scenario: the true trajectory, error-free IMU increments
// integrated from its continuous motion, the sensor errors on top, and the records streamed to a
// sink.
#include <functional>

#include "ldvrig/nav/drive_files/drive_io.hpp"
#include "ldvrig/nav/simulator/scenario.hpp"

namespace ldvrig::nav {

struct SimulationSummary {
  double duration_s = 0.0;
  double distance_m = 0.0;
  double max_displacement_m = 0.0;  // farthest horizontal distance from the start
  ImuErrors imu_errors;  // as drawn
  // The odometer's pitch misalignment: the body's pitch below the road from its load, at the
  // drive's start and at its end (a load change moves it between; roughness and squat move it by
  // tenths of a degree about it, to and fro). The heading's is the LDV's phi_mz.
  double odometer_pitch_start_rad = 0.0, odometer_pitch_end_rad = 0.0;
  std::size_t imu_samples = 0, ldv_samples = 0, gnss_fixes = 0, truth_samples = 0, odometer_samples = 0;
};

// progress(fraction) is called about a hundred times over the run.
SimulationSummary simulate_drive(const ScenarioConfig& config, DriveSink& sink,
                                 const std::function<void(double)>& progress = {});

}  // namespace ldvrig::nav
