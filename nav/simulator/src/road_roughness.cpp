#include "ldvrig/nav/simulator/road_roughness.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace ldvrig::nav {

namespace {
constexpr double kBumpWidthS = 0.08;  // a bump's Gaussian width
}

RoadRoughness::RoadRoughness(const RoughnessSpec& spec, std::vector<LoadChange> loads, double duration_s,
                             std::uint64_t seed)
    : spec_(spec), loads_(std::move(loads)) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
  // Body bounce near 1.2 to 1.8 Hz, wheel hop near 10 Hz; pitch modes near 1 to 2 Hz.
  const double bounce_hz[] = {1.2, 1.7, 2.6, 10.5};
  const double bounce_share[] = {0.5, 0.3, 0.15, 0.05};
  for (int i = 0; i < 4; ++i)
    bounce_.push_back({spec.bounce_amplitude_m * bounce_share[i], 2.0 * std::numbers::pi * bounce_hz[i], phase(rng)});
  const double pitch_hz[] = {1.05, 1.55, 2.2};
  const double pitch_share[] = {0.5, 0.3, 0.2};
  for (int i = 0; i < 3; ++i)
    pitch_modes_.push_back({spec.pitch_amplitude_rad * pitch_share[i], 2.0 * std::numbers::pi * pitch_hz[i], phase(rng)});
  if (spec.bumps_per_minute > 0.0) {
    std::exponential_distribution<double> gap(spec.bumps_per_minute / 60.0);
    for (double t = gap(rng); t < duration_s; t += gap(rng)) bump_times_.push_back(t);
  }
}

// x (2 - x) of x = |speed| / full speed, then 1: its rate is continuous, so the body's is (the
// IMU's increments integrate it on sub-steps that a jump in rate would throw off).
double RoadRoughness::envelope(double speed) const {
  const double x = std::min(1.0, std::abs(speed) / spec_.full_roughness_speed_mps);
  return x * (2.0 - x);
}

double RoadRoughness::jolt_velocity(double t, double speed) const {
  const double e = envelope(speed);
  if (e == 0.0) return 0.0;
  double v = 0.0;
  for (const Mode& m : bounce_) v += m.amplitude * m.omega * std::cos(m.omega * t + m.phase);
  // A bump: the derivative of a Gaussian in height, i.e. up then down within a fraction of a second.
  const auto first = std::lower_bound(bump_times_.begin(), bump_times_.end(), t - 5.0 * kBumpWidthS);
  for (auto it = first; it != bump_times_.end() && *it < t + 5.0 * kBumpWidthS; ++it) {
    const double x = (t - *it) / kBumpWidthS;
    v += -spec_.bump_peak_velocity_mps * std::sqrt(std::numbers::e) * x * std::exp(-0.5 * x * x);
  }
  return e * v;
}

RoadRoughness::Pitch RoadRoughness::pitch(double t, double speed, double accel, double jerk) const {
  const double e = envelope(speed);
  const double x = std::abs(speed) / spec_.full_roughness_speed_mps;
  const double e_rate = x < 1.0 ? 2.0 * (1.0 - x) * (speed < 0.0 ? -accel : accel) / spec_.full_roughness_speed_mps : 0.0;
  double modes = 0.0, modes_rate = 0.0;
  for (const Mode& m : pitch_modes_) {
    const double phase = m.omega * t + m.phase;
    modes += m.amplitude * std::sin(phase);
    modes_rate += m.amplitude * m.omega * std::cos(phase);
  }
  Pitch p{e * modes + spec_.squat_rad_per_mps2 * accel, e_rate * modes + e * modes_rate + spec_.squat_rad_per_mps2 * jerk};
  for (const LoadChange& l : loads_) {
    const double tau = std::clamp((t - l.t) / l.seconds, 0.0, 1.0);
    p.angle += l.delta_pitch_rad * 0.5 * (1.0 - std::cos(std::numbers::pi * tau));
    if (tau > 0.0 && tau < 1.0) p.rate += l.delta_pitch_rad * 0.5 * std::numbers::pi / l.seconds * std::sin(std::numbers::pi * tau);
  }
  return p;
}

}  // namespace ldvrig::nav
