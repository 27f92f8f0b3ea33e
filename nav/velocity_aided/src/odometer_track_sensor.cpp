// The odometer as the calibration filter's track sensor: its scale factor and its pitch and
// heading misalignments (odometer_model.hpp), the classic odometer calibration from the DGPS.
#include <cmath>
#include <numbers>

#include "ldvrig/nav/drive_files/read_ahead.hpp"
#include "ldvrig/nav/inertial/ins_error_model.hpp"
#include "ldvrig/nav/velocity_sensors/odometer_model.hpp"
#include "track_sensor.hpp"

namespace ldvrig::nav {

namespace {

using VecX = Eigen::VectorXd;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSecondsPerHour = 3600.0;
enum State { kScale, kPitch, kHeading, kStates };

class OdometerTrackSensor final : public TrackSensor {
 public:
  OdometerTrackSensor(const std::filesystem::path& dir, const CalibrationOptions& o, double start_t) : o_(o), reader_(dir) {
    do has_next_ = reader_.next(next_);
    while (has_next_ && next_.t < start_t - 1e-6);
    if (o.fixed_odometer) assumed_ = *o.fixed_odometer;
    assumed_.no_slip_point_b = o.no_slip_point_b;
    installed_ = InstalledOdometer(assumed_);
  }

  int state_count() const override { return kStates; }

  VecX prior_variance() const override {
    if (o_.fixed_odometer) return VecX::Zero(kStates);  // known: no update moves them
    const double angle = std::pow(o_.prior_odometer_angle_deg * kDeg, 2);
    return (VecX(kStates) << o_.prior_odometer_scale * o_.prior_odometer_scale, angle, angle).finished();
  }

  VecX drift_per_s() const override {
    if (o_.fixed_odometer) return VecX::Zero(kStates);
    const auto per_s = [](double per_rth) { return per_rth * per_rth / kSecondsPerHour; };
    return (VecX(kStates) << per_s(o_.odometer_scale_rw_rth), per_s(o_.odometer_pitch_rw_deg_rth * kDeg),
            per_s(o_.odometer_heading_rw_deg_rth * kDeg))
        .finished();
  }

  std::optional<TrackSample> next_until(double t) override {
    if (!has_next_ || next_.t > t + 1e-6) return std::nullopt;
    last_ = next_;
    has_next_ = reader_.next(next_);
    return TrackSample{last_.t, last_.valid};
  }

  Vec3 velocity(const Mat3& C_b_n, const Vec3& rate_b, const Vec3&, Rows3& h, int first) const override {
    const OdometerVelocity ov = installed_.velocity_with_jacobian(last_.speed_mps, C_b_n, rate_b);
    h.block<3, 3>(0, ins_state::kAttitude) = ov.jacobian.attitude;
    h.col(first + kScale) = ov.jacobian.scale;
    h.col(first + kPitch) = ov.jacobian.pitch;
    h.col(first + kHeading) = ov.jacobian.heading;
    return ov.v_n;
  }

  // The speed's white noise integrated along the vehicle's forward axis, and what the model
  // misses as a velocity white noise, across the ground and up (ldv_calibration.hpp).
  Mat3 track_noise(const Mat3& C, double dt) const override {
    const Vec3 forward_n = C * installed_.velocity_b(1.0 + assumed_.errors.scale, Vec3::Zero());
    const double speed_var = o_.odometer_noise_mps * o_.odometer_noise_mps / o_.odometer_rate_hz * dt;
    const double across = o_.odometer_model_mps_rthz * o_.odometer_model_mps_rthz, up = o_.odometer_vertical_mps_rthz * o_.odometer_vertical_mps_rthz;
    Mat3 q = forward_n * forward_n.transpose() * speed_var;
    q.diagonal() += Vec3(across, across, up) * dt;
    return q;
  }

  VecX values() const override {
    const OdometerErrors& e = assumed_.errors;
    return (VecX(kStates) << e.scale, e.pitch, e.heading).finished();
  }

  void correct(const VecX& dx) override {
    assumed_.errors.scale += dx(kScale);
    assumed_.errors.pitch += dx(kPitch);
    assumed_.errors.heading += dx(kHeading);
    installed_ = InstalledOdometer(assumed_);
  }

  void publish(const VecX& v, const VecX& sigma, bool smoothed, CalibrationResult& r) const override {
    OdometerEstimate e;
    e.errors = {v(kScale), v(kPitch), v(kHeading)};
    e.sigma = sigma.head<kStates>();
    (smoothed ? r.odometer_smoothed : r.odometer) = e;
  }

  void record(const VecX& sigma, CalibrationEpoch& e) const override {
    e.odometer = OdometerEstimate{assumed_.errors, sigma.head<kStates>()};
  }

 private:
  CalibrationOptions o_;
  ReadAhead<OdometerSample> reader_;
  OdometerSample next_, last_;
  bool has_next_ = false;
  OdometerInstallation assumed_;
  InstalledOdometer installed_{assumed_};
};

}  // namespace

std::unique_ptr<TrackSensor> odometer_track_sensor(const std::filesystem::path& dir, const CalibrationOptions& o, double start_t) {
  return std::make_unique<OdometerTrackSensor>(dir, o, start_t);
}

}  // namespace ldvrig::nav
