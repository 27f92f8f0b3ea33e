#pragma once
// Static alignment: coarse (analytic, from the mean specific force and angular rate) and fine
// (a Kalman filter over the static period with zero velocity as its measurement; 13 min by
// default, as in the paper). Heading comes from gyrocompassing, so its error is bounded below by
// the east gyro bias over the horizontal Earth rate.
//
// A static period that was not: every zero-velocity update has an innovation test (chi-square on
// its 3 rows at gate_sigma); motion_zupts refused in a row say the vehicle moved. The motion began
// where the increments first show it: the first second, within the 10 s before, whose mean specific
// force or rate leaves the coarse period's by more than 0.02 m/s^2 or 0.1 deg/s (a creep whose
// acceleration the increments show only as it starts). The alignment then ends there, if at least
// min_static_s remain, and says so (motion_t); the samples after it are the navigator's. An
// estimated bias beyond max_bias_factor times the specification's is an error: a static period
// that moved, or an IMU not the one specified; never accepted silently.
#include <optional>
#include <stdexcept>
#include <vector>

#include "ldvrig/nav/inertial/imu_spec.hpp"
#include "ldvrig/nav/inertial/insmech.hpp"

namespace ldvrig::nav {

// Attitude from mean specific force and angular rate at rest (TRIAD on gravity and Earth rate).
Quat coarse_alignment(const Vec3& mean_specific_force_b, const Vec3& mean_rate_b, double lat);

struct AlignmentOptions {
  double coarse_s = 60.0;          // first seconds used by the coarse alignment
  double zupt_sigma_mps = 0.01;    // zero-velocity measurement noise
  double zupt_interval_s = 0.1;
  double gate_sigma = 3.72;        // ZUPT innovation gate, as a normal sigma (p = 0.9999)
  int motion_zupts = 3;            // ZUPTs refused in a row that say the vehicle moved
  double min_static_s = 90.0;      // the shortest static period an alignment may be cut to
  double max_bias_factor = 10.0;   // an estimated bias beyond this many times the specification's is an error
  ImuSpec imu;                     // noise and bias priors of the filter
};

struct AlignmentResult {
  NavState state;                  // attitude and position at the end of the static period
  ConingSculling history;          // the samples that ended there (for coning and sculling)
  Vec3 gyro_bias = Vec3::Zero();   // rad/s, as estimated (east component barely observable)
  Vec3 accel_bias = Vec3::Zero();  // m/s^2
  Vec3 attitude_sigma = Vec3::Zero();  // rad, 1-sigma of (east, north, up) at the end
  // Covariance of the residual errors at the end: attitude (3), velocity (3), gyro bias (3),
  // accelerometer bias (3), relative to the compensation above; a later filter starts from it.
  Eigen::Matrix<double, 12, 12> covariance = Eigen::Matrix<double, 12, 12>::Zero();
  std::optional<double> motion_t;  // s: the static period moved from here, and the alignment ended here
  std::size_t refused_zupts = 0;   // in the period aligned over (at most motion_zupts - 1 in a row)
};

// What the static period cannot be: an alignment cut below min_static_s, a bias out of spec.
class AlignmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// samples: the IMU output of the static period, in order; position: where it stood. Throws
// AlignmentError for a period that moved too soon or biases beyond the specification.
AlignmentResult align_static(const std::vector<ImuSample>& samples, const Geodetic& position,
                             const AlignmentOptions& options);

}  // namespace ldvrig::nav
