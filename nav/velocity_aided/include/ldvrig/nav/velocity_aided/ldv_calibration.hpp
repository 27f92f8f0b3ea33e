#pragma once
// The paper's DGPS-aided Kalman calibration of the 2D LDV (sections 3 and 4), closed loop; and
// the same filter for a wheel-speed sensor (options.sensor = odometer): its states are then the
// odometer's scale factor and its pitch and heading misalignments, its velocity the speed along
// the vehicle's forward axis with the non-holonomic constraints (no sideways or upward motion at
// the rear axle), and its track the odometer's dead reckoning (src/track_sensor.hpp).
//
// States: the 12 INS errors of ins_error_model.hpp, then phi_mz, dtheta_1, dtheta_2, then the
// optional LDV states (common scale factor; lever arm in b; output delay), the optional GNSS
// antenna's lever arm in b, the optional DGPS error (Gauss-Markov, east, north, up), then the
// position error of the LDV's track (east, north, up). Each LDV state is the truth minus the value the
// filter currently assumes; after every update it is added to the assumed value and reset
// (closed loop), like the INS errors.
//
// The LDV's track: the LDV's velocity in n (with the INS attitude and the assumed parameters)
// integrated from sample to sample, a dead reckoning beside the INS. Its error grows by the
// integral of the LDV velocity's Jacobian rows times the states (the covariance carries that
// integral, step by step), plus the probes' white noise integrated.
//
// Measurement, once per update interval (1 s, as in the paper), from one DGPS fix at its own
// time (gnss_latency_s below): the INS position minus the fix (east, north) and the track's position minus the same fix (east,
// north, up). The fix's noise is white and common to both blocks, and R carries it once: the
// filter in effect compares the LDV's track with the INS and both with the DGPS, and counts each
// fix once. (A DGPS velocity formed from two fixes, as the paper does, shares each fix with the
// next interval's; treated as independent, it made the dtheta sigmas 50 times too large.)
//
// Vertical channel: the INS has no vertical states. Its height and vertical velocity follow
// the DGPS (height interpolated, vertical velocity from its slope over a second), as a real
// system would slave them to its height reference; the track's up row compares the LDV's
// height change with the DGPS's over the whole drive, which is what pins dtheta_1 - dtheta_2.
//
// With the smoother, every accepted update stores its correction, the gain of the backward pass
// A_k = P+_k Phi' (P-_{k+1})^-1 and P+_k - A_k P-_{k+1} A_k'; after the drive the
// Rauch-Tung-Striebel recursion runs back to the first update (the corrections fed back by the
// closed loop are added back in on the way), giving the parameters as the whole drive sees them.
//
// A fix whose normalized innovation squared fails the chi-square gate with the track's rows is
// tried again without them (counted in ldv_rows_rejected: what the LDV's model lacks, a lever arm
// or a delay, builds up in the track), and the track starts afresh from the INS; a fix that fails
// without them too is rejected and counted, and the next update spans from the last accepted one;
// after 10 s of refused fixes the filter has lost the DGPS and restarts from a fix: position from
// it, and the covariance of the attitude, velocity and biases reopened to the alignment's priors
// and the LDV parameters' widened tenfold (its correlations dropped), so that it can take fixes
// again and its estimates move as far as they have to.
//
// Process noise: the IMU's random walks and bias instability (imu_spec.hpp) and a small random
// walk of the LDV's angles and scale. A gap in the IMU data (imu_gaps.hpp) adds what its
// interpolated increments may miss: the rates changing unseen by up to kGapAngularAccel and the
// specific force by kGapJerk, the angle error growing as a L^2 / 2 over a gap of L s, the
// velocity's as j L^2 / 2, the position's as j L^3 / 6 (a 10 ms gap: 5e-6 rad; 1 s: 0.05 rad).
// During an outage the INS and the track run free and the covariance grows; an update more than
// max_interval_s after the last counts as an outage restart. Over invalid LDV samples the track
// holds the last valid velocity (its covariance grows by what an acceleration of 2 m/s^2 would
// move it); after a hold longer than max_ldv_hold_s the update is made without the track's rows
// and the track starts afresh.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ldvrig/nav/inertial/chi_square.hpp"
#include "ldvrig/nav/inertial/navigation_run.hpp"
#include "ldvrig/nav/velocity_sensors/ldv_installation.hpp"
#include "ldvrig/nav/velocity_sensors/ldv_model.hpp"
#include "ldvrig/nav/velocity_sensors/odometer_model.hpp"
#include "ldvrig/nav/velocity_sensors/velocity_sensor.hpp"

namespace ldvrig::nav {

struct CalibrationOptions {
  // The velocity sensor whose track the filter keeps: the LDV (ldv.csv) or a wheel-speed sensor
  // (odo.csv, odometer_model.hpp), whose states are its scale factor and its pitch and heading
  // misalignments in place of the LDV's.
  VelocitySensor sensor = VelocitySensor::ldv;
  bool smoother = false;              // backward Rauch-Tung-Striebel pass over the stored updates
  bool estimate_scale = false;
  bool estimate_lever_arm = false;
  bool estimate_delay = false;
  double update_interval_s = 1.0;
  // How late the receiver tags its fixes: a fix tagged t holds the position of t - latency. Each
  // fix is used at its own time: at the first IMU epoch at or after it, the INS and the track
  // taken back to it along their velocities.
  double gnss_latency_s = 0.0;
  // Where the GNSS antenna is, from the IMU in b (m): a fix is of the antenna, C_b_n l away from
  // the IMU; optionally estimated. And the vehicle's no-slip point (ldv_installation.hpp).
  Vec3 gnss_antenna_b = Vec3::Zero();
  bool estimate_antenna = false;
  double prior_antenna_m = 0.5;
  Vec3 no_slip_point_b = Vec3::Zero();
  // The DGPS's noise: white (0), or a first-order Gauss-Markov process of this time constant with
  // the fixes' sigma, carried as three states (east, north, up) that the fixes are compared with.
  double gnss_correlation_s = 0.0;
  // A lag-one autocorrelation of the fixes' normalized innovations above this says the DGPS's
  // noise is not what the filter assumes (calibrate: calibrated false). On the paper drive: white
  // noise assumed and given, 0.00; Gauss-Markov noise of 5 to 300 s taken for white, 0.82 to 0.99;
  // the filter told of it, 0.12 (30 s) to 0.45 (300 s), what its vertical channel, slaved to the
  // fixes' heights, leaves.
  double max_innovation_autocorrelation = 0.5;
  double max_interval_s = 2.5;        // an update farther than this from the last one counts as after an outage
  double covariance_interval_s = 0.1; // covariance propagation step
  double gate_sigma = 3.72;           // gate on NIS at the chi-square quantile of this normal sigma (p = 0.9999)
  double ldv_noise_mps = 0.003;       // per probe and sample
  double ldv_rate_hz = 100.0;         // the LDV's sample rate (its noise integrates into the track): the drive's rates_hz.ldv
  double ldv_model_mps_rthz = 1e-4;   // what the linear model of the track misses, as velocity white noise
  double max_ldv_hold_s = 0.2;        // longest run of invalid LDV samples the track bridges by holding its velocity
  ImuSpec imu;                        // process noise and bias priors
  // The LDV's parameters drift a little (temperature, the mount settling): a random walk, so that
  // the filter never holds them exactly. Over a 2 h drive 1.4e-5 deg, below their sigma.
  double ldv_angle_rw_deg_rth = 1e-5;  // phi_mz, dtheta1, dtheta2, deg/sqrt(h)
  double ldv_scale_rw_rth = 1e-6;      // scale, 1/sqrt(h)
  double prior_phi_mz_deg = 1.0, prior_dtheta_deg = 2.0, prior_scale = 0.01, prior_lever_arm_m = 0.5,
         prior_delay_s = 0.05;
  double theta_d = kDesignInclinationRad;
  // Navigation with known parameters (a calib.json): the filter starts from them and holds them.
  std::optional<LdvInstallation> fixed_ldv;
  // The odometer: its speed's white noise per sample at its rate (the drive's rates_hz.odometer);
  // what its model misses, as velocity white noise: across the ground (slip under acceleration and
  // in turns) and up (the body pitching over the road as it squats and brakes and on the bumps,
  // which the non-holonomic constraints take for motion: 0.2 deg of squat at 15 m/s is 5 cm/s);
  // its parameters' priors and drift: the pitch over the road changes with the load (a random walk
  // of 0.1 deg/sqrt(h) follows a change of 0.3 deg within the hour), the heading and the scale
  // hardly at all; and known parameters (a calib.json) for navigation.
  double odometer_noise_mps = 0.02;
  double odometer_rate_hz = 10.0;
  double odometer_model_mps_rthz = 0.0003;
  double odometer_vertical_mps_rthz = 0.005;
  double prior_odometer_scale = 0.05, prior_odometer_angle_deg = 3.0;
  double odometer_pitch_rw_deg_rth = 0.1, odometer_heading_rw_deg_rth = 1e-5, odometer_scale_rw_rth = 1e-6;
  std::optional<OdometerInstallation> fixed_odometer;
  // The navigator's position is the LDV track's (dead reckoning with the INS's attitude, reset to
  // the filter's best estimate at every update): what carries the solution through an outage.
  bool report_track = false;
  // Through a DGPS outage, tie the INS to the LDV's track once per update interval (navigation).
  bool bridge_outages = false;
};

// The odometer's parameters and their 1-sigma (scale, pitch rad, heading rad).
struct OdometerEstimate {
  OdometerErrors errors;
  Vec3 sigma = Vec3::Zero();
};

// The calibration's state at one update: the series of the paper's Fig. 8.
struct CalibrationEpoch {
  double t = 0.0;
  LdvErrors ldv;
  Vec3 sigma_ldv = Vec3::Zero();  // rad: phi_mz, dtheta1, dtheta2
  std::optional<OdometerEstimate> odometer;  // with the odometer as the sensor, in place of the LDV's
  double nis = 0.0;
  int rows = 0;
  bool accepted = true;
};

// The LDV parameters and their 1-sigma, as one estimator saw them.
struct LdvEstimate {
  LdvErrors ldv;
  Vec3 sigma_ldv = Vec3::Zero();   // rad: phi_mz, dtheta1, dtheta2
  double sigma_scale = 0.0;
};

struct CalibrationResult {
  // With the odometer as the sensor: its parameters (forward, and smoothed); the LDV's stay zero.
  std::optional<OdometerEstimate> odometer, odometer_smoothed;
  LdvErrors ldv;                   // phi_mz, dtheta1, dtheta2 (rad), scale: the forward filter's
  Vec3 sigma_ldv = Vec3::Zero();   // rad
  std::optional<LdvEstimate> smoothed;  // with the smoother: at the first update, from the whole drive
  double sigma_scale = 0.0;
  Vec3 lever_arm_b = Vec3::Zero(), sigma_lever_arm = Vec3::Zero();
  Vec3 gnss_antenna_b = Vec3::Zero(), sigma_gnss_antenna = Vec3::Zero();
  double delay_s = 0.0, sigma_delay_s = 0.0;
  Vec3 gyro_bias = Vec3::Zero();   // rad/s, b
  Vec3 accel_bias = Vec3::Zero();  // m/s^2, b (z from the alignment only)
  Vec3 sigma_gyro_bias = Vec3::Zero();
  Eigen::Vector2d sigma_accel_bias = Eigen::Vector2d::Zero();
  std::size_t updates = 0, rejected_fixes = 0, ldv_rows_skipped = 0, outage_restarts = 0;
  std::size_t ldv_rows_rejected = 0;  // updates whose track rows the gate refused (made without them)
  std::size_t restarts = 0;           // every fix refused for 10 s: restarted from the DGPS position
  std::size_t bridge_updates = 0;     // INS tied to the LDV's track in outages (bridge_outages)
  // The lag-one autocorrelation of the normalized innovations of the INS's rows over consecutive
  // accepted updates (east and north pooled): about 0 for white DGPS noise that the filter models.
  double innovation_autocorrelation = 0.0;
  std::size_t innovation_pairs = 0;
  Vec3 gnss_error = Vec3::Zero();  // m, ENU: with gnss_correlation_s, the Gauss-Markov state at the end
  std::size_t ldv_updates = 0;  // updates with the LDV's rows: none, and nothing of the LDV was measured
  // What the drive offered the filter: the maneuvers that make the parameters observable.
  double turned_deg = 0.0;          // sum of |heading changes| while moving
  double speed_changes_mps = 0.0;   // sum of |changes of horizontal speed|
  std::vector<CalibrationEpoch> series;
};

// A navigator that runs the calibration filter alongside the IMU stream; result is filled as
// it runs and holds the final calibration when run_navigation returns.
NavigatorFactory ldv_calibration_navigator(const std::filesystem::path& drive_dir, const CalibrationOptions& options,
                                           std::shared_ptr<CalibrationResult> result);

}  // namespace ldvrig::nav
