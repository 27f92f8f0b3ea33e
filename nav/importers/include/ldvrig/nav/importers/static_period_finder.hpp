#pragma once
// Finds where a drive's first standstill ends, from the IMU alone: in windows of one second, the
// mean angular rate and specific force; the vehicle moves in the first window whose mean differs
// from that of the windows before it by more than 0.1 m/s^2 (a car pulls away at 1 m/s^2 and
// more; 0.6 deg of tilt from someone getting in stays below it) or 0.5 deg/s. The standstill ends
// a second before that window.
#include <optional>
#include <string>

#include "ldvrig/nav/earth/nav_state.hpp"

namespace ldvrig::nav {

class StaticPeriodFinder {
 public:
  static constexpr double kWindowS = 1.0, kMarginS = 1.0, kForceStepMps2 = 0.1, kRateStepDegS = 0.5;

  void add(const ImuSample& s);
  // Seconds from the first sample's interval start to the end of the standstill; none while the
  // vehicle has not yet moved.
  std::optional<double> static_s() const { return static_s_; }

 private:
  void close_window();

  std::optional<double> first_t_, static_s_;
  double last_t_ = 0.0, window_start_ = 0.0, window_s_ = 0.0;
  Vec3 window_dtheta_ = Vec3::Zero(), window_dv_ = Vec3::Zero();
  Vec3 rest_rate_sum_ = Vec3::Zero(), rest_force_sum_ = Vec3::Zero();
  int rest_windows_ = 0;
};

}  // namespace ldvrig::nav
