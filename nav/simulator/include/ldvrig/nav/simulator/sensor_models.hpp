#pragma once
// What the simulated sensors add to the truth: IMU biases and random walks, LDV errors, noise
// and dropouts, an odometer's scale, slip, quantization and noise, DGPS noise, outages and outliers. Specs are in the units of data sheets; each
// model draws from its own random stream so that changing one sensor leaves the others alone.
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "ldvrig/nav/drive_files/drive_records.hpp"
#include "ldvrig/nav/inertial/imu_spec.hpp"
#include "ldvrig/nav/velocity_sensors/ldv_model.hpp"

namespace ldvrig::nav {

// The IMU errors as drawn for one drive.
struct ImuErrors {
  Vec3 gyro_bias = Vec3::Zero();   // rad/s
  Vec3 accel_bias = Vec3::Zero();  // m/s^2
  double arw = 0.0;                // rad/sqrt(s)
  double vrw = 0.0;                // m/s/sqrt(s)
};

class ImuErrorModel {
 public:
  ImuErrorModel(const ImuSpec& spec, std::uint64_t seed);
  const ImuErrors& errors() const { return errors_; }
  ImuSample apply(const ImuSample& exact, double dt);

 private:
  ImuErrors errors_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

struct LdvSimSpec {
  LdvErrors truth;                      // phi_mz, dtheta1, dtheta2 (rad), scale
  double theta_d = kDesignInclinationRad;
  double noise_mps = 0.003;             // white noise per probe and sample
  double dropout_fraction = 0.0;        // share of samples marked invalid
  double dropout_mean_samples = 20.0;   // mean length of a dropout burst
  Vec3 lever_arm_b = Vec3::Zero();      // m, LDV relative to the IMU, in b
  double delay_s = 0.0;                 // each sample reports the velocity of delay_s before its time
  double rate_hz = 100.0;
};

class LdvSimulator {
 public:
  LdvSimulator(const LdvSimSpec& spec, std::uint64_t seed);
  // velocity_m: velocity of the ground point under the LDV relative to it, in m.
  LdvSample sample(double t, const Vec3& velocity_m);

 private:
  LdvSimSpec spec_;
  LdvModel model_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  bool in_dropout_ = false;
};

// A wheel-speed sensor: the wheels roll along the road at the route's speed; it reports that
// speed times (1 + scale), off by the driven wheels' slip (a share of the speed per m/s^2 of
// acceleration: they spin faster while accelerating, slower while braking), plus white noise,
// in steps of its quantum (a CAN bus's resolution). Its misalignments are the IMU's on the body
// (the heading: phi_mz, the pitch: the body's over the road), so the simulator knows them.
struct OdometerSimSpec {
  double scale = 0.02;           // tyre radius off by 2 %
  double slip_per_mps2 = 0.002;  // 0.2 % of the speed per m/s^2
  double noise_mps = 0.02;
  double quantum_mps = 0.01;     // 0: not quantized
  double rate_hz = 10.0;
};

class OdometerSimulator {
 public:
  OdometerSimulator(const OdometerSimSpec& spec, std::uint64_t seed);
  OdometerSample sample(double t, double road_speed_mps, double accel_mps2);

 private:
  OdometerSimSpec spec_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
};

struct GnssSpec {
  double rate_hz = 10.0;
  double sigma_horizontal_m = 0.1;
  double sigma_up_m = 0.02;
  std::vector<GnssOutage> outages;
  double outlier_fraction = 0.0;
  double outlier_m = 20.0;
  double time_offset_s = 0.0;  // the receiver's epochs come this long after the IMU's (below one IMU interval)
  double latency_s = 0.0;      // a fix tagged t holds the position of t - latency_s
  Vec3 antenna_b = Vec3::Zero();  // m: the antenna from the IMU in b; the fixes are of it
  double correlation_s = 0.0;     // > 0: the noise is a first-order Gauss-Markov process of this time constant (same sigma)
};

class GnssSimulator {
 public:
  GnssSimulator(const GnssSpec& spec, std::uint64_t seed);
  bool in_outage(double t) const;
  GnssFix fix(double t, const Geodetic& truth);

 private:
  GnssSpec spec_;
  std::mt19937_64 rng_;
  std::optional<double> last_t_;
  Vec3 correlated_ = Vec3::Zero();
  std::normal_distribution<double> unit_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace ldvrig::nav
