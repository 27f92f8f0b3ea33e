#pragma once
// Road roughness and suspension: what the body does beyond following the road. Vertical jolts
// (the body bouncing on its springs, and single bumps), pitch oscillation, pitch with
// acceleration (squat and dive) and a step in pitch when the load changes. These move the LDV's
// beams against the road and are why a 2D LDV exists: a 1D LDV reads them as speed.
#include <cstdint>
#include <vector>

namespace ldvrig::nav {

struct RoughnessSpec {
  double bounce_amplitude_m = 0.01;        // body bounce, summed over its modes
  double pitch_amplitude_rad = 0.0035;     // pitch oscillation, summed over its modes (0.2 deg)
  double bumps_per_minute = 4.0;           // single bumps while driving
  double bump_peak_velocity_mps = 0.05;    // vertical velocity at a bump's peak
  double squat_rad_per_mps2 = 0.004;       // nose up while accelerating, down while braking
  double full_roughness_speed_mps = 10.0;  // roughness grows with speed up to here (x (2 - x) of its share)
};

// A change of load: body pitch steps by delta over a few seconds at time t.
struct LoadChange {
  double t = 0.0;
  double delta_pitch_rad = 0.0;
  double seconds = 3.0;
};

class RoadRoughness {
 public:
  RoadRoughness(const RoughnessSpec& spec, std::vector<LoadChange> loads, double duration_s, std::uint64_t seed);

  // Vertical velocity of the body relative to the road (ENU up), m/s.
  double jolt_velocity(double t, double speed) const;
  // Body pitch relative to the road, rad, and its rate, rad/s (jerk: the rate of accel).
  struct Pitch {
    double angle, rate;
  };
  Pitch pitch(double t, double speed, double accel, double jerk) const;

 private:
  struct Mode {
    double amplitude, omega, phase;
  };
  double envelope(double speed) const;

  RoughnessSpec spec_;
  std::vector<LoadChange> loads_;
  std::vector<Mode> bounce_;
  std::vector<Mode> pitch_modes_;
  std::vector<double> bump_times_;  // sorted
};

}  // namespace ldvrig::nav
