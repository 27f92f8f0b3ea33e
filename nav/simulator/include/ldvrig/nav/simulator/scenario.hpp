#pragma once
// Simulated drives: the scenarios and every value a user may override.
#include <cstdint>
#include <string>
#include <vector>

#include "ldvrig/nav/simulator/road_roughness.hpp"
#include "ldvrig/nav/simulator/route.hpp"
#include "ldvrig/nav/simulator/sensor_models.hpp"

namespace ldvrig::nav {

struct ScenarioConfig {
  std::string name = "paper";
  std::uint64_t seed = 1;
  Geodetic start;                 // rad, rad, m
  double initial_yaw_deg = 30.0;
  double static_s = 780.0;        // standing still at the start, for alignment
  double speed_scale = 1.0;       // multiplies every driving speed of the route
  double imu_hz = 100.0;
  // The IMU's increments are integrated from the continuous motion on sub-steps at this rate
  // or faster (continuous_imu.hpp).
  double substep_hz = 1000.0;
  double truth_hz = 10.0;
  ImuSpec imu;
  LdvSimSpec ldv;
  OdometerSimSpec odometer;
  GnssSpec gnss;
  RoughnessSpec roughness;
  double load_change_deg = 0.3;   // body pitch step when the load changes at the far end
  // The route is driven by the no-slip point (the rear axle's middle), here from the IMU in b
  // (vehicle_motion.hpp).
  Vec3 no_slip_point_b = Vec3::Zero();
};

// Known scenario names: "paper" (the seed experiment: 13 min static, out and back along a
// winding road at most 7.9 km from the start, 55.6 km in about 2.1 h near 28.2 N 112.9 E),
// "long" (the same drive along a straighter road that goes 19.3 km out), "short" (2 min static, a 10-minute loop for tests) and
// "straight" (one straight road at constant speed: no turns, no speed changes).
std::vector<std::string> scenario_names();
ScenarioConfig scenario_defaults(const std::string& name);  // throws std::invalid_argument

// Zeroes every sensor error: biases, noise, LDV errors, DGPS noise, dropouts.
void make_error_free(ScenarioConfig& c);

struct ScenarioRoute {
  Route route;
  std::vector<LoadChange> loads;
};
ScenarioRoute build_route(const ScenarioConfig& c);

}  // namespace ldvrig::nav
