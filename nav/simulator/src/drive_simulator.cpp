#include "ldvrig/nav/simulator/drive_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ldvrig/nav/simulator/continuous_imu.hpp"
#include "ldvrig/nav/simulator/vehicle_motion.hpp"

namespace ldvrig::nav {

namespace {

// How many samples at slow_hz one sample at fast_hz makes; the rates must divide.
long decimation(double fast_hz, double slow_hz, const std::string& what) {
  const double ratio = fast_hz / slow_hz;
  const long n = std::lround(ratio);
  if (!(slow_hz > 0.0) || n < 1 || std::abs(ratio - static_cast<double>(n)) > 1e-9)
    throw std::invalid_argument(what + ": the slower rate must divide the faster");
  return n;
}

// Independent random streams for the parts of one drive, from its seed (splitmix64).
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

TruthSample truth_of(const NavState& s) {
  return {s.t, s.pos, s.v_n, euler_from_dcm(s.q_b_n.toRotationMatrix())};
}

}  // namespace

SimulationSummary simulate_drive(const ScenarioConfig& c, DriveSink& sink, const std::function<void(double)>& progress) {
  const ScenarioRoute sr = build_route(c);
  const RoadRoughness roughness(c.roughness, sr.loads, sr.route.duration(), stream_seed(c.seed, 0));
  const VehicleMotion motion(sr.route, roughness, c.ldv.truth.phi_mz, c.no_slip_point_b);
  ImuErrorModel imu_errors(c.imu, stream_seed(c.seed, 1));
  LdvSimulator ldv(c.ldv, stream_seed(c.seed, 2));
  GnssSimulator gnss(c.gnss, stream_seed(c.seed, 3));
  OdometerSimulator odometer(c.odometer, stream_seed(c.seed, 4));

  // An LDV at the IMU's rate or below it (its rate divides the IMU's), or faster (a multiple of it).
  const long ldv_per_epoch = c.ldv.rate_hz > c.imu_hz ? decimation(c.ldv.rate_hz, c.imu_hz, "the LDV and IMU rates") : 1;
  const long every_ldv = ldv_per_epoch > 1 ? 1 : decimation(c.imu_hz, c.ldv.rate_hz, "the IMU and LDV rates");
  const long every_gnss = decimation(c.imu_hz, c.gnss.rate_hz, "the IMU and DGPS rates");
  const long every_truth = decimation(c.imu_hz, c.truth_hz, "the IMU and truth rates");
  const long every_odometer = decimation(c.imu_hz, c.odometer.rate_hz, "the IMU and odometer rates");
  const long epochs = std::lround(sr.route.duration() * c.imu_hz);
  if (c.gnss.time_offset_s < 0.0 || c.gnss.time_offset_s * c.imu_hz >= 1.0)
    throw std::invalid_argument("the DGPS time offset must lie within one IMU interval");
  if (!(c.substep_hz >= c.imu_hz)) throw std::invalid_argument("the IMU's sub-step rate must be at least its rate");
  const int substeps = static_cast<int>(std::ceil(c.substep_hz / c.imu_hz - 1e-9));

  SimulationSummary summary;
  summary.duration_s = sr.route.duration();
  summary.distance_m = sr.route.distance();
  summary.imu_errors = imu_errors.errors();
  // The road's direction in b is Rz(phi_mz) Rx(-body pitch over the road) y (vehicle_motion.hpp).
  for (const LoadChange& l : sr.loads) (l.t <= 0.0 ? summary.odometer_pitch_start_rad : summary.odometer_pitch_end_rad) -= l.delta_pitch_rad;
  summary.odometer_pitch_end_rad += summary.odometer_pitch_start_rad;

  ContinuousImu imu(
      [&motion](double t) {
        const VehiclePose p = motion.at(t);
        return BodyMotion{p.C_b_n, p.omega_nb_b, p.v_n};
      },
      c.start, 0.0, substeps, motion.breakpoints());
  NavState state = imu.state();
  const long progress_every = std::max(1L, epochs / 100);
  for (long k = 0; k <= epochs; ++k) {
    const double t = static_cast<double>(k) / c.imu_hz;
    const VehiclePose pose = motion.at(t);
    if (k > 0) {
      const double dt = t - state.t;
      sink.imu(imu_errors.apply(imu.next(t), dt));
      state = imu.state();
      ++summary.imu_samples;
    }

    // The LDV's samples up to this epoch: every every_ldv-th epoch, or ldv_per_epoch of them in
    // the interval that ends here (an LDV faster than the IMU).
    const long samples = ldv_per_epoch > 1 ? (k == 0 ? 1 : ldv_per_epoch) : (k % every_ldv == 0 ? 1 : 0);
    for (long j = samples - 1; j >= 0; --j) {
      const double t_sample = t - static_cast<double>(j) / c.ldv.rate_hz;
      const double t_seen = t_sample - c.ldv.delay_s;
      const VehiclePose seen = t_seen == t ? pose : motion.at(t_seen);
      sink.ldv(ldv.sample(t_sample, seen.C_m_n.transpose() * VehicleMotion::velocity_of(seen, c.ldv.lever_arm_b)));
      ++summary.ldv_samples;
    }
    if (k % every_odometer == 0) {
      const RoutePoint r = sr.route.at(t);
      sink.odometer(odometer.sample(t, r.speed, r.accel));
      ++summary.odometer_samples;
    }
    if (k % every_gnss == 0 && !gnss.in_outage(t)) {
      // Tagged at its own epoch, of the position a latency before it (trapezoidal from this epoch).
      const double tag = t + c.gnss.time_offset_s, held = tag - c.gnss.latency_s;
      const VehiclePose held_pose = held == t ? pose : motion.at(held);
      const Geodetic imu_at = held == t ? state.pos : displace(state.pos, 0.5 * (state.v_n + held_pose.v_n) * (held - t));
      sink.gnss(gnss.fix(tag, c.gnss.antenna_b.isZero() ? imu_at : displace(imu_at, held_pose.C_b_n * c.gnss.antenna_b)));
      ++summary.gnss_fixes;
    }
    if (k % every_truth == 0) {
      sink.truth(truth_of(state));
      summary.max_displacement_m = std::max(summary.max_displacement_m, enu_offset(c.start, state.pos).head<2>().norm());
      ++summary.truth_samples;
    }
    if (progress && k % progress_every == 0) progress(static_cast<double>(k) / static_cast<double>(epochs));
  }
  if (progress) progress(1.0);
  return summary;
}

}  // namespace ldvrig::nav
