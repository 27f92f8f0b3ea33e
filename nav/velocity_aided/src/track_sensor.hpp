#pragma once
// What the calibration filter needs of a velocity sensor (the LDV, or an odometer): its samples in
// time order, each turned into the IMU's velocity in n with the Jacobian rows of that velocity's
// error for the attitude and for the sensor's own states, the white noise its samples integrate
// into the track, and its states' values, corrections and estimate. The filter's track, its DGPS
// rows and its covariance are the same whichever sensor it calibrates (ldv_calibration.hpp).
#include <filesystem>
#include <memory>
#include <optional>

#include "ldvrig/nav/velocity_aided/ldv_calibration.hpp"

namespace ldvrig::nav {

// Three rows over the states, without a heap allocation (the most states: 12 + 3 + 1 + 3 + 1 + 3 + 3 + 3).
constexpr int kMaxCalibrationStates = 29;
using Rows3 = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor, 3, kMaxCalibrationStates>;

struct TrackSample {
  double t = 0.0;
  bool valid = true;
};

class TrackSensor {
 public:
  virtual ~TrackSensor() = default;
  virtual int state_count() const = 0;
  // Its states' prior variances (zero where its parameters are known and held) and their random
  // walk's variance per second.
  virtual Eigen::VectorXd prior_variance() const = 0;
  virtual Eigen::VectorXd drift_per_s() const = 0;
  // The next sample no later than t (within a microsecond), or none.
  virtual std::optional<TrackSample> next_until(double t) = 0;
  // The last sample's IMU velocity in n; its Jacobian goes into h: the attitude's columns and its
  // own states' from column first. rate_b: b's rate over the ground; accel_n: the kinematic one.
  virtual Vec3 velocity(const Mat3& C_b_n, const Vec3& rate_b, const Vec3& accel_n, Rows3& h, int first) const = 0;
  // What its samples' white noise adds to the track's position over dt (m^2, ENU).
  virtual Mat3 track_noise(const Mat3& C_b_n, double dt) const = 0;
  virtual Eigen::VectorXd values() const = 0;
  virtual void correct(const Eigen::VectorXd& dx) = 0;  // dx: its states, truth minus assumed
  // Its parameters into the result: the forward filter's, or (smoothed) the whole drive's.
  virtual void publish(const Eigen::VectorXd& values, const Eigen::VectorXd& sigma, bool smoothed, CalibrationResult& r) const = 0;
  virtual void record(const Eigen::VectorXd& sigma, CalibrationEpoch& e) const = 0;
};

// The LDV of ldv.csv and the odometer of odo.csv, their samples from start_t on.
std::unique_ptr<TrackSensor> ldv_track_sensor(const std::filesystem::path& dir, const CalibrationOptions& o, double start_t);
std::unique_ptr<TrackSensor> odometer_track_sensor(const std::filesystem::path& dir, const CalibrationOptions& o, double start_t);

}  // namespace ldvrig::nav
