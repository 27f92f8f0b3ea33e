// The LDV as the calibration filter's track sensor: phi_mz, dtheta1, dtheta2, then the optional
// scale, lever arm and delay (ldv_calibration.hpp).
#include <cmath>
#include <numbers>

#include "ldvrig/nav/drive_files/read_ahead.hpp"
#include "ldvrig/nav/inertial/ins_error_model.hpp"
#include "ldvrig/nav/velocity_sensors/ldv_installation.hpp"
#include "track_sensor.hpp"

namespace ldvrig::nav {

namespace {

using VecX = Eigen::VectorXd;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSecondsPerHour = 3600.0;

class LdvTrackSensor final : public TrackSensor {
 public:
  LdvTrackSensor(const std::filesystem::path& dir, const CalibrationOptions& o, double start_t) : o_(o), reader_(dir) {
    do has_next_ = reader_.next(next_);
    while (has_next_ && next_.t < start_t - 1e-6);
    assumed_.theta_d = o.theta_d;
    if (o.fixed_ldv) assumed_ = *o.fixed_ldv;
    assumed_.no_slip_point_b = o.no_slip_point_b;
    installed_ = InstalledLdv(assumed_);
    int n = 3;
    if (o.estimate_scale) scale_ = n++;
    if (o.estimate_lever_arm) {
      lever_arm_ = n;
      n += 3;
    }
    if (o.estimate_delay) delay_ = n++;
    count_ = n;
  }

  int state_count() const override { return count_; }

  VecX prior_variance() const override {
    VecX p = VecX::Zero(count_);
    // Known angles have no variance: no update moves them.
    const double known = o_.fixed_ldv ? 0.0 : 1.0;
    p(0) = known * std::pow(o_.prior_phi_mz_deg * kDeg, 2);
    p(1) = p(2) = known * std::pow(o_.prior_dtheta_deg * kDeg, 2);
    if (scale_ >= 0) p(scale_) = o_.prior_scale * o_.prior_scale;
    if (lever_arm_ >= 0) p.segment<3>(lever_arm_).setConstant(o_.prior_lever_arm_m * o_.prior_lever_arm_m);
    if (delay_ >= 0) p(delay_) = o_.prior_delay_s * o_.prior_delay_s;
    return p;
  }

  VecX drift_per_s() const override {
    VecX q = VecX::Zero(count_);
    if (o_.fixed_ldv) return q;  // known ones stay known
    const double angle = o_.ldv_angle_rw_deg_rth * kDeg;
    q.head<3>().setConstant(angle * angle / kSecondsPerHour);
    if (scale_ >= 0) q(scale_) = o_.ldv_scale_rw_rth * o_.ldv_scale_rw_rth / kSecondsPerHour;
    return q;
  }

  std::optional<TrackSample> next_until(double t) override {
    if (!has_next_ || next_.t > t + 1e-6) return std::nullopt;
    last_ = next_;
    has_next_ = reader_.next(next_);
    return TrackSample{last_.t, last_.valid};
  }

  Vec3 velocity(const Mat3& C_b_n, const Vec3& rate_b, const Vec3& accel_n, Rows3& h, int first) const override {
    const LdvVelocity lv = installed_.velocity_with_jacobian({last_.v1, last_.v2}, C_b_n, rate_b, accel_n);
    const LdvVelocityJacobian& j = lv.jacobian;
    h.block<3, 3>(0, ins_state::kAttitude) = j.attitude;
    h.col(first) = j.phi_mz;
    h.block<3, 2>(0, first + 1) = j.dtheta;
    if (scale_ >= 0) h.col(first + scale_) = j.scale;
    if (lever_arm_ >= 0) h.block<3, 3>(0, first + lever_arm_) = j.lever_arm;
    if (delay_ >= 0) h.col(first + delay_) = j.delay;
    return lv.v_n;
  }

  // The probes' white noise integrated into the track (through the model's inverse, forward and
  // vertical in m), and what the linear model misses, as a velocity white noise.
  Mat3 track_noise(const Mat3& C, double dt) const override {
    const double sample_dt = 1.0 / o_.ldv_rate_hz;
    const double forward = std::sqrt(0.5) / std::cos(assumed_.theta_d), up = std::sqrt(0.5) / std::sin(assumed_.theta_d);
    const Vec3 probe_var_m = Vec3(0.0, forward * forward, up * up) * (o_.ldv_noise_mps * o_.ldv_noise_mps * sample_dt * dt);
    return C * probe_var_m.asDiagonal() * C.transpose() + Mat3::Identity() * (o_.ldv_model_mps_rthz * o_.ldv_model_mps_rthz * dt);
  }

  VecX values() const override {
    VecX v = VecX::Zero(count_);
    v << assumed_.errors.phi_mz, assumed_.errors.dtheta1, assumed_.errors.dtheta2, VecX::Zero(count_ - 3);
    if (scale_ >= 0) v(scale_) = assumed_.errors.scale;
    if (lever_arm_ >= 0) v.segment<3>(lever_arm_) = assumed_.lever_arm_b;
    if (delay_ >= 0) v(delay_) = assumed_.delay_s;
    return v;
  }

  void correct(const VecX& dx) override {
    assumed_.errors.phi_mz += dx(0);
    assumed_.errors.dtheta1 += dx(1);
    assumed_.errors.dtheta2 += dx(2);
    if (scale_ >= 0) assumed_.errors.scale += dx(scale_);
    if (lever_arm_ >= 0) assumed_.lever_arm_b += dx.segment<3>(lever_arm_);
    if (delay_ >= 0) assumed_.delay_s += dx(delay_);
    installed_ = InstalledLdv(assumed_);
  }

  void publish(const VecX& v, const VecX& sigma, bool smoothed, CalibrationResult& r) const override {
    LdvEstimate e;
    e.ldv = assumed_.errors;
    e.ldv.phi_mz = v(0);
    e.ldv.dtheta1 = v(1);
    e.ldv.dtheta2 = v(2);
    if (scale_ >= 0) {
      e.ldv.scale = v(scale_);
      e.sigma_scale = sigma(scale_);
    }
    e.sigma_ldv = sigma.head<3>();
    if (smoothed) {
      r.smoothed = e;
      return;
    }
    r.ldv = e.ldv;
    r.sigma_ldv = e.sigma_ldv;
    r.sigma_scale = e.sigma_scale;
    r.lever_arm_b = assumed_.lever_arm_b;
    if (lever_arm_ >= 0) r.sigma_lever_arm = sigma.segment<3>(lever_arm_);
    r.delay_s = assumed_.delay_s;
    r.sigma_delay_s = delay_ >= 0 ? sigma(delay_) : 0.0;
  }

  void record(const VecX& sigma, CalibrationEpoch& e) const override {
    e.ldv = assumed_.errors;
    e.sigma_ldv = sigma.head<3>();
  }

 private:
  CalibrationOptions o_;
  ReadAhead<LdvSample> reader_;
  LdvSample next_, last_;
  bool has_next_ = false;
  LdvInstallation assumed_;
  InstalledLdv installed_{assumed_};  // assumed_'s constant terms, made anew when an update moves it
  int scale_ = -1, lever_arm_ = -1, delay_ = -1, count_ = 3;  // the states, from the sensor's first
};

}  // namespace

std::unique_ptr<TrackSensor> ldv_track_sensor(const std::filesystem::path& dir, const CalibrationOptions& o, double start_t) {
  return std::make_unique<LdvTrackSensor>(dir, o, start_t);
}

}  // namespace ldvrig::nav
