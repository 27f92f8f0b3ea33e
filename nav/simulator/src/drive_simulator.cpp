#include "ldvrig/nav/simulator/drive_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ldvrig/nav/simulator/imu_synthesis.hpp"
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
  const VehicleMotion motion(sr.route, roughness, c.ldv.truth.phi_mz);
  ImuErrorModel imu_errors(c.imu, stream_seed(c.seed, 1));
  LdvSimulator ldv(c.ldv, stream_seed(c.seed, 2));
  GnssSimulator gnss(c.gnss, stream_seed(c.seed, 3));

  // An LDV at the IMU's rate or below it (its rate divides the IMU's), or faster (a multiple of it).
  const long ldv_per_epoch = c.ldv.rate_hz > c.imu_hz ? decimation(c.ldv.rate_hz, c.imu_hz, "the LDV and IMU rates") : 1;
  const long every_ldv = ldv_per_epoch > 1 ? 1 : decimation(c.imu_hz, c.ldv.rate_hz, "the IMU and LDV rates");
  const long every_gnss = decimation(c.imu_hz, c.gnss.rate_hz, "the IMU and DGPS rates");
  const long every_truth = decimation(c.imu_hz, c.truth_hz, "the IMU and truth rates");
  const long epochs = std::lround(sr.route.duration() * c.imu_hz);
  if (c.gnss.time_offset_s < 0.0 || c.gnss.time_offset_s * c.imu_hz >= 1.0)
    throw std::invalid_argument("the DGPS time offset must lie within one IMU interval");
  const bool has_lever_arm = !c.ldv.lever_arm_b.isZero();
  // The IMU's velocity: the route's (its no-slip point's) less the rotation's about it.
  const auto imu_velocity = [&](const VehiclePose& p, double at_t) -> Vec3 {
    if (c.no_slip_point_b.isZero()) return p.v_n;
    return p.v_n - p.C_b_n * motion.body_rate(at_t).cross(c.no_slip_point_b);
  };

  SimulationSummary summary;
  summary.duration_s = sr.route.duration();
  summary.distance_m = sr.route.distance();
  summary.imu_errors = imu_errors.errors();

  NavState state;
  ImuSynthesizer synth(state);  // replaced at k = 0 below
  const long progress_every = std::max(1L, epochs / 100);
  for (long k = 0; k <= epochs; ++k) {
    const double t = static_cast<double>(k) / c.imu_hz;
    const VehiclePose pose = motion.at(t);
    NavState next;
    next.t = t;
    next.q_b_n = Quat(pose.C_b_n);
    next.v_n = imu_velocity(pose, t);
    if (k == 0) {
      next.pos = c.start;
      synth = ImuSynthesizer(next);
    } else {
      next.pos = position_update(state.pos, state.v_n, next.v_n, t - state.t);
      sink.imu(imu_errors.apply(synth.next(next), t - state.t));
      ++summary.imu_samples;
    }
    state = next;

    // The LDV's samples up to this epoch: every every_ldv-th epoch, or ldv_per_epoch of them in
    // the interval that ends here (an LDV faster than the IMU).
    const long samples = ldv_per_epoch > 1 ? (k == 0 ? 1 : ldv_per_epoch) : (k % every_ldv == 0 ? 1 : 0);
    for (long j = samples - 1; j >= 0; --j) {
      const double t_sample = t - static_cast<double>(j) / c.ldv.rate_hz;
      const double t_seen = t_sample - c.ldv.delay_s;
      const VehiclePose seen = t_seen == t ? pose : motion.at(t_seen);
      Vec3 v_ldv_n = t_seen == t ? next.v_n : imu_velocity(seen, t_seen);
      if (has_lever_arm) v_ldv_n += seen.C_b_n * motion.body_rate(t_seen).cross(c.ldv.lever_arm_b);
      sink.ldv(ldv.sample(t_sample, seen.C_m_n.transpose() * v_ldv_n));
      ++summary.ldv_samples;
    }
    if (k % every_gnss == 0 && !gnss.in_outage(t)) {
      // Tagged at its own epoch, of the position a latency before it (trapezoidal from this epoch).
      const double tag = t + c.gnss.time_offset_s, held = tag - c.gnss.latency_s;
      const VehiclePose held_pose = held == t ? pose : motion.at(held);
      const Geodetic imu_at = held == t ? state.pos : displace(state.pos, 0.5 * (state.v_n + imu_velocity(held_pose, held)) * (held - t));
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
