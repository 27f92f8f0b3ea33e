#include "ldvrig/nav/simulator/sensor_models.hpp"

#include <cmath>
#include <numbers>

namespace ldvrig::nav {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kStandardGravity = 9.80665;

double random_sign(std::mt19937_64& rng) { return (rng() & 1U) ? 1.0 : -1.0; }
}  // namespace

ImuErrorModel::ImuErrorModel(const ImuSpec& spec, std::uint64_t seed) : rng_(seed) {
  for (int i = 0; i < 3; ++i) errors_.gyro_bias[i] = random_sign(rng_) * spec.gyro_bias_deg_h * kDeg / 3600.0;
  for (int i = 0; i < 3; ++i) errors_.accel_bias[i] = random_sign(rng_) * spec.accel_bias_ug * 1e-6 * kStandardGravity;
  errors_.arw = spec.arw_deg_rth * kDeg / 60.0;
  errors_.vrw = spec.vrw_ug_rthz * 1e-6 * kStandardGravity;
}

ImuSample ImuErrorModel::apply(const ImuSample& exact, double dt) {
  ImuSample s = exact;
  const double sd_theta = errors_.arw * std::sqrt(dt), sd_v = errors_.vrw * std::sqrt(dt);
  for (int i = 0; i < 3; ++i) {
    s.dtheta[i] += errors_.gyro_bias[i] * dt + sd_theta * unit_(rng_);
    s.dv[i] += errors_.accel_bias[i] * dt + sd_v * unit_(rng_);
  }
  return s;
}

LdvSimulator::LdvSimulator(const LdvSimSpec& spec, std::uint64_t seed)
    : spec_(spec), model_(spec.truth, spec.theta_d), rng_(seed) {}

LdvSample LdvSimulator::sample(double t, const Vec3& velocity_m) {
  LdvSample s;
  s.t = t;
  if (spec_.dropout_fraction > 0.0) {
    // A two-state Markov chain whose bursts average dropout_mean_samples and whose share of
    // invalid samples is dropout_fraction.
    const double p_end = 1.0 / spec_.dropout_mean_samples;
    const double p_start = p_end * spec_.dropout_fraction / (1.0 - spec_.dropout_fraction);
    in_dropout_ = in_dropout_ ? uniform_(rng_) >= p_end : uniform_(rng_) < p_start;
  }
  if (in_dropout_) {
    s.v1 = s.v2 = 0.0;
    s.valid = false;
    return s;
  }
  const ProbeSpeeds p = model_.probe_speeds(velocity_m);
  s.v1 = p.v1 + spec_.noise_mps * unit_(rng_);
  s.v2 = p.v2 + spec_.noise_mps * unit_(rng_);
  return s;
}

OdometerSimulator::OdometerSimulator(const OdometerSimSpec& spec, std::uint64_t seed) : spec_(spec), rng_(seed) {}

OdometerSample OdometerSimulator::sample(double t, double road_speed_mps, double accel_mps2) {
  const double slipping = road_speed_mps * (1.0 + spec_.slip_per_mps2 * accel_mps2);
  double speed = (1.0 + spec_.scale) * slipping + spec_.noise_mps * unit_(rng_);
  if (spec_.quantum_mps > 0.0) speed = spec_.quantum_mps * std::round(speed / spec_.quantum_mps);
  return {t, std::max(speed, 0.0), true};  // a wheel-speed sensor reports no negative speed
}

GnssSimulator::GnssSimulator(const GnssSpec& spec, std::uint64_t seed) : spec_(spec), rng_(seed) {}

bool GnssSimulator::in_outage(double t) const {
  for (const GnssOutage& o : spec_.outages)
    if (t >= o.start_s && t < o.start_s + o.duration_s) return true;
  return false;
}

GnssFix GnssSimulator::fix(double t, const Geodetic& truth) {
  const Vec3 white(spec_.sigma_horizontal_m * unit_(rng_), spec_.sigma_horizontal_m * unit_(rng_), spec_.sigma_up_m * unit_(rng_));
  Vec3 noise = white;
  if (spec_.correlation_s > 0.0) {
    // First-order Gauss-Markov of the same sigma: each fix keeps rho of the last one's error.
    const double rho = last_t_ ? std::exp(-(t - *last_t_) / spec_.correlation_s) : 0.0;
    correlated_ = rho * correlated_ + std::sqrt(1.0 - rho * rho) * white;
    noise = correlated_;
  }
  last_t_ = t;
  if (spec_.outlier_fraction > 0.0 && uniform_(rng_) < spec_.outlier_fraction) {
    const double direction = 2.0 * std::numbers::pi * uniform_(rng_);
    noise += spec_.outlier_m * Vec3(std::cos(direction), std::sin(direction), 0.0);
  }
  GnssFix f;
  f.t = t;
  f.pos = displace(truth, noise);
  f.sigma_enu = Vec3(spec_.sigma_horizontal_m, spec_.sigma_horizontal_m, spec_.sigma_up_m);
  return f;
}

}  // namespace ldvrig::nav
