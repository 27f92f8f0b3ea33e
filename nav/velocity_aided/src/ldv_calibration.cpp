#include "ldvrig/nav/velocity_aided/ldv_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ldvrig/nav/drive_files/drive_io.hpp"
#include "ldvrig/nav/inertial/ins_error_model.hpp"
#include "ldvrig/nav/inertial/pure_ins.hpp"
#include "track_sensor.hpp"

namespace ldvrig::nav {

namespace {

using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;
using namespace ins_state;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kStandardGravity = 9.80665;
constexpr double kTrackModelVar = 1e-3 * 1e-3;  // m^2: the track's position at the fix's instant
constexpr double kHeldAcceleration = 2.0;       // m/s^2: how far the velocity may change while held
constexpr double kLostAfterS = 10.0;            // every fix refused this long: the filter has lost the DGPS
constexpr double kRestartVelocityVar = 0.5 * 0.5;
constexpr double kRestartParameterWidening = 10.0;  // the LDV parameters' sigma after a restart, times
constexpr double kGapAngularAccel = 0.1;        // rad/s^2: how fast the rates may change unseen in an IMU gap
constexpr double kGapJerk = 2.0;                // m/s^3: the same for the specific force
constexpr double kWhiteShare = 0.1;  // with Gauss-Markov DGPS noise: a white floor of this share of its sigma

// Where each state lives in the state vector: the INS's, the sensor's (track_sensor.hpp), then
// the GNSS antenna's lever arm, the DGPS error and the track.
struct Layout {
  int sensor = kCount, sensor_states = 0;
  int antenna = -1, gnss = -1;
  int track = -1;  // the sensor track's position error, east, north, up (m)
  int n = kCount;
  Layout(const CalibrationOptions& o, int sensor_state_count) : sensor_states(sensor_state_count) {
    n += sensor_states;
    if (o.estimate_antenna) {
      antenna = n;
      n += 3;
    }
    if (o.gnss_correlation_s > 0.0) {
      gnss = n;
      n += 3;
    }
    track = n;
    n += 3;
  }
};

// The LDV's own dead-reckoned track: its velocity in n integrated (trapezoidal) from the last
// update, and the integral of its Jacobian rows over the current covariance step, which carries
// the parameters' errors into the track's position error. Over invalid samples the last valid
// velocity is held; the longest hold since the last update says whether the track can be trusted.
struct LdvTrack {
  Geodetic anchor;                    // the track's position at the last update
  Vec3 moved = Vec3::Zero();          // m, ENU, since the anchor
  Rows3 h_step;                        // integral of the rows over the covariance step
  double longest_hold = 0.0;          // s, since the last update
  double hold_variance = 0.0;         // m^2 per axis, what the holds since the last update may have missed
  bool has_prev = false;
  double prev_t = 0.0;
  Vec3 prev_v = Vec3::Zero();
  Rows3 prev_h;
  double hold_start = -1.0;           // the last valid sample's time while holding, else < 0

  Geodetic position() const { return displace(anchor, moved); }
  void reanchor(const Geodetic& at) {
    anchor = at;
    moved.setZero();
    longest_hold = hold_start >= 0.0 ? prev_t - hold_start : 0.0;
    hold_variance = 0.0;
  }
  void add(double t, const Vec3& v, const Rows3& h) {
    if (has_prev) {
      const double dt = t - prev_t;
      moved += 0.5 * (prev_v + v) * dt;
      h_step += 0.5 * (prev_h + h) * dt;
    }
    end_hold(t);
    has_prev = true;
    prev_t = t;
    prev_v = v;
    prev_h = h;
  }
  // An invalid sample: hold the last valid velocity (the vehicle's acceleration over the hold is
  // what the track misses).
  void hold(double t) {
    if (!has_prev) return;
    const double dt = t - prev_t;
    moved += prev_v * dt;
    h_step += prev_h * dt;
    if (hold_start < 0.0) hold_start = prev_t;
    prev_t = t;
  }

 private:
  void end_hold(double t) {
    if (hold_start < 0.0) return;
    const double held = t - hold_start;
    longest_hold = std::max(longest_hold, held);
    const double missed = 0.5 * kHeldAcceleration * held * held;
    hold_variance += missed * missed;
    hold_start = -1.0;
  }
};

class LdvCalibrationFilter final : public Navigator {
 public:
  LdvCalibrationFilter(const std::filesystem::path& dir, const AlignmentResult& a, const DriveReferences& refs,
                       const CalibrationOptions& o, std::shared_ptr<CalibrationResult> result)
      // The track starts at the end of the alignment: the samples before it are not its.
      : o_(o),
        sensor_(o.sensor == VelocitySensor::odometer ? odometer_track_sensor(dir, o, a.state.t) : ldv_track_sensor(dir, o, a.state.t)),
        layout_(o, sensor_->state_count()), ins_(a.state, a.history), vertical_(DriveReferences{refs.gnss, {}}),
        fixes_(refs.gnss), result_(std::move(result)), gyro_bias_(a.gyro_bias), accel_bias_(a.accel_bias),
        antenna_b_(o.gnss_antenna_b) {
    gnss_var_ = refs.gnss.front().sigma_enu.cwiseAbs2();
    init_covariance(a);
    track_.anchor = a.state.pos;
    track_.h_step = Rows3::Zero(3, layout_.n);
    last_update_t_ = a.state.t;
    if (o_.smoother) transition_since_update_ = MatX::Identity(layout_.n, layout_.n);
    while (next_fix_ < fixes_.size() && fixes_[next_fix_].t <= a.state.t + 1e-6) ++next_fix_;
    publish();
    output_ = ins_.state();
  }

  const NavState& state() const override { return o_.report_track ? output_ : ins_.state(); }

  void update(const ImuSample& raw) override {
    const double dt = raw.t - ins_.state().t;
    const ImuSample s = without_biases(raw, gyro_bias_, accel_bias_, dt);
    const Quat q_before = ins_.state().q_b_n;
    ins_.update(s);
    follow_vertical_reference(ins_, vertical_, antenna_b_);
    const NavState& st = ins_.state();

    track_maneuvers(st);
    cov_force_ += st.q_b_n * s.dv;
    cov_elapsed_ += dt;
    if (cov_elapsed_ >= o_.covariance_interval_s - 1e-9) propagate_covariance();

    // Kinematic acceleration from the accelerometers (Coriolis, 1e-3 m/s^2, left out).
    accumulate_samples(s, dt, q_before, st.q_b_n * s.dv / dt + Vec3(0.0, 0.0, -ellipsoid_at(ins_.latitude_terms(), st.pos.h).gravity));
    // A fix at the first epoch at or after the time it holds (its tag less the receiver's latency).
    while (next_fix_ < fixes_.size() && fixes_[next_fix_].t - o_.gnss_latency_s <= st.t + 1e-6) {
      GnssFix fix = fixes_[next_fix_++];
      fix.t -= o_.gnss_latency_s;
      if (fix.t >= last_update_t_ + o_.update_interval_s - 0.5 * dt) dgps_update(fix);
    }
    // No fix this interval and none due: an outage.
    const bool fix_due = next_fix_ < fixes_.size() && fixes_[next_fix_].t - o_.gnss_latency_s <= st.t + o_.max_interval_s;
    if (o_.bridge_outages && !fix_due && st.t >= last_update_t_ + o_.update_interval_s - 0.5 * dt) bridge_update(st.t);
    if (o_.report_track) {
      output_ = ins_.state();
      output_.pos = track_.position();
    }
  }

 private:
  // The sensor's states' variances, a view into a covariance's diagonal.
  Eigen::VectorBlock<Eigen::Diagonal<MatX>> sensor_diagonal(MatX& P) const {
    return P.diagonal().segment(layout_.sensor, layout_.sensor_states);
  }

  void init_covariance(const AlignmentResult& a) {
    P_ = MatX::Zero(layout_.n, layout_.n);
    // Attitude, velocity and bias errors with their correlations as the alignment left them.
    const int from[] = {0, 1, 2, 3, 4, 6, 7, 8, 9, 10};
    const int to[] = {kAttitude, kAttitude + 1, kAttitude + 2, kVelocity, kVelocity + 1,
                      kGyroBias, kGyroBias + 1, kGyroBias + 2, kAccelBias, kAccelBias + 1};
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) P_(to[i], to[j]) = a.covariance(from[i], from[j]);
    P_(kPosition, kPosition) = P_(kPosition + 1, kPosition + 1) = 0.05 * 0.05;
    sensor_diagonal(P_) = sensor_->prior_variance();
    if (layout_.antenna >= 0) {
      // The start was placed from the fixes with the assumed lever arm: its position's error is
      // C dl (east, north), the lever arm's error carried into it.
      const int l = layout_.antenna;
      P_.block(l, l, 3, 3).diagonal().setConstant(o_.prior_antenna_m * o_.prior_antenna_m);
      const Eigen::Matrix<double, 2, 3> C_en = a.state.q_b_n.toRotationMatrix().topRows<2>();
      P_.block(kPosition, l, 2, 3) = C_en * P_.block(l, l, 3, 3);
      P_.block(l, kPosition, 3, 2) = P_.block(kPosition, l, 2, 3).transpose();
      P_.block(kPosition, kPosition, 2, 2) += C_en * P_.block(l, l, 3, 3) * C_en.transpose();
    }
    if (layout_.gnss >= 0) P_.block(layout_.gnss, layout_.gnss, 3, 3).diagonal() = gnss_var_;
    prior_ = P_.diagonal();
    start_track_at_ins(std::pow(0.05, 2));
  }

  // The track starts where the INS is: east and north with the INS's position error (the same
  // error, so the same rows of P), up with the DGPS height's variance.
  void start_track_at_ins(double up_variance) {
    const int t = layout_.track;
    P_.middleRows(t, 3).setZero();
    P_.middleCols(t, 3).setZero();
    P_.middleRows(t, 2) = P_.middleRows(kPosition, 2);
    P_.middleCols(t, 2) = P_.middleCols(kPosition, 2);
    P_(t + 2, t + 2) = up_variance;
    if (layout_.antenna >= 0) {
      // The INS's height is the antenna's less (C l)_z with the assumed l: the track's height
      // error is (C dl)_z, and nothing vertical observes the lever arm's vertical part.
      const int l = layout_.antenna;
      const Eigen::RowVector3d c_up = ins_.state().q_b_n.toRotationMatrix().row(2);
      P_.row(t + 2) = c_up * P_.middleRows(l, 3);
      P_.col(t + 2) = P_.row(t + 2).transpose();
      P_(t + 2, t + 2) = up_variance + c_up * P_.block(l, l, 3, 3) * c_up.transpose();
    }
    track_.reanchor(ins_.state().pos);
  }

  // Every 0.1 s: heading and speed changes while moving.
  void track_maneuvers(const NavState& st) {
    if (st.t - maneuver_t_ < 0.1) return;
    const double speed = st.v_n.head<2>().norm();
    const double yaw = euler_from_dcm(st.q_b_n.toRotationMatrix()).yaw;
    if (maneuver_t_ > 0.0) {
      if (speed > 1.0) result_->turned_deg += std::abs(std::remainder(yaw - maneuver_yaw_, 2.0 * std::numbers::pi)) / kDeg;
      result_->speed_changes_mps += std::abs(speed - maneuver_speed_);
    }
    maneuver_t_ = st.t;
    maneuver_yaw_ = yaw;
    maneuver_speed_ = speed;
  }

  void finish() override {
    if (!o_.smoother || corrections_.size() < 2) return;
    // Back from the last update, whose smoothed error is zero in its own (corrected) frame.
    VecX x = VecX::Zero(layout_.n);
    MatX P = last_posterior_;
    for (std::size_t k = gains_.size(); k-- > 0;) {
      x = gains_[k] * (x + corrections_[k + 1]);
      P = residuals_[k] + gains_[k] * P * gains_[k].transpose();
    }
    const VecX values = assumed_at_update_.front() + x.segment(layout_.sensor, layout_.sensor_states);
    sensor_->publish(values, sensor_diagonal(P).cwiseSqrt(), true, *result_);
  }

  // Before an accepted update: the backward gain from the previous update to this one.
  void store_smoother_step(const MatX& prior) {
    if (!o_.smoother) return;
    if (!corrections_.empty()) {
      // A = P+ Phi' (P-)^-1, from the symmetric solve (P-) A' = Phi P+.
      const MatX A = prior.ldlt().solve(transition_since_update_ * last_posterior_).transpose();
      gains_.push_back(A);
      residuals_.push_back(last_posterior_ - A * prior * A.transpose());
    }
  }

  // Phi = [[Phi_ins, 0, 0], [0, I, 0], [G_ins, G_ldv, I]]: the INS errors move by their dynamics,
  // the LDV's parameters are constants and the track's error grows by the integral of its rows.
  void propagate_covariance() {
    const double dt = cov_elapsed_;
    const Mat12 F = ins_error_dynamics(ins_.state(), cov_force_ / dt);
    const Mat12 Fdt = F * dt;
    const Mat12 Phi_ins = Mat12::Identity() + Fdt + 0.5 * Fdt * Fdt;
    const int t = layout_.track;
    // Phi P Phi' by its blocks: only the INS rows that move (attitude, velocity, position: the
    // biases are constants, their rows of Phi are I's) and the track's rows differ from I.
    // Lazy (coefficient-wise) products: at these sizes Eigen's blocked GEMM spends more time
    // packing its operands than multiplying them.
    constexpr int kMoving = kGyroBias;
    const auto phi_moving = Phi_ins.topRows<kMoving>();
    scratch_ = P_;
    scratch_.topRows<kMoving>() = phi_moving.lazyProduct(P_.topRows<kCount>());
    scratch_.middleRows(t, 3) += track_.h_step.lazyProduct(P_);
    P_ = scratch_;
    P_.leftCols<kMoving>() = scratch_.leftCols<kCount>().lazyProduct(phi_moving.transpose());
    P_.middleCols(t, 3) += scratch_.lazyProduct(track_.h_step.transpose());
    // The DGPS error decays by phi and is driven to keep its variance (Phi's rows for it: phi I).
    const double gnss_phi = layout_.gnss >= 0 ? std::exp(-dt / o_.gnss_correlation_s) : 1.0;
    if (layout_.gnss >= 0) {
      P_.middleRows(layout_.gnss, 3) *= gnss_phi;
      P_.middleCols(layout_.gnss, 3) *= gnss_phi;
      P_.block(layout_.gnss, layout_.gnss, 3, 3).diagonal() += gnss_var_ * (1.0 - gnss_phi * gnss_phi);
      gnss_error_ *= gnss_phi;
    }
    if (o_.smoother) {
      MatX Phi = MatX::Identity(layout_.n, layout_.n);
      Phi.topLeftCorner<kCount, kCount>() = Phi_ins;
      Phi.middleRows(t, 3) += track_.h_step;
      if (layout_.gnss >= 0) Phi.block(layout_.gnss, layout_.gnss, 3, 3) *= gnss_phi;
      transition_since_update_ = Phi * transition_since_update_;
    }
    P_.topLeftCorner<kCount, kCount>() += ins_process_noise(o_.imu, dt);
    add_parameter_drift(dt);
    P_.block<3, 3>(layout_.track, layout_.track) += track_noise(dt);
    track_.h_step.setZero();
    cov_force_.setZero();
    cov_elapsed_ = 0.0;
  }

  // The sensor's parameters' random walk (known ones stay known).
  void add_parameter_drift(double dt) { sensor_diagonal(P_) += sensor_->drift_per_s() * dt; }


  // An IMU gap: what the bridge's interpolated increments may have missed (see the header).
  void imu_gap(const ImuGap& gap) override {
    const double l = gap.length_s;
    const double angle = 0.5 * kGapAngularAccel * l * l, velocity = 0.5 * kGapJerk * l * l, position = kGapJerk * l * l * l / 6.0;
    for (int k = 0; k < 3; ++k) P_(kAttitude + k, kAttitude + k) += angle * angle;
    for (int k = 0; k < 2; ++k) {
      P_(kVelocity + k, kVelocity + k) += velocity * velocity;
      P_(kPosition + k, kPosition + k) += position * position;
    }
    // A long gap ends a segment: the track, integrated with the bridged attitude, starts afresh.
    if (gap.long_gap) track_.longest_hold = std::max(track_.longest_hold, gap.length_s);
  }

  Mat3 track_noise(double dt) const { return sensor_->track_noise(ins_.state().q_b_n.toRotationMatrix(), dt); }

  // The sensor's samples up to this epoch into the track, each rotated with the attitude at its
  // own time (interpolated over the epoch from q_before).
  void accumulate_samples(const ImuSample& s, double dt, const Quat& q_before, const Vec3& accel_n) {
    std::optional<Vec3> rate_b;  // computed once, for an epoch with samples
    while (const std::optional<TrackSample> x = sensor_->next_until(s.t)) {
      if (!x->valid) {
        track_.hold(x->t);
        continue;
      }
      if (!rate_b) rate_b = rate_over_ground_b(s, dt, q_before, frame_rates(ins_.state().pos, ins_.latitude_terms(), ins_.state().v_n));
      const double w = std::clamp(1.0 - (s.t - x->t) / dt, 0.0, 1.0);
      const Mat3 C = w == 1.0 ? ins_.state().q_b_n.toRotationMatrix() : q_before.slerp(w, ins_.state().q_b_n).toRotationMatrix();
      Rows3 h = Rows3::Zero(3, layout_.n);
      const Vec3 v_n = sensor_->velocity(C, *rate_b, accel_n, h, layout_.sensor);
      track_.add(x->t, v_n, h);
    }
  }

  // Rows: the INS position minus the DGPS fix (east, north), and the LDV track's position minus
  // the same fix (east, north, up). Both share the fix's noise, and the fix's noise is white, so
  // R is exact and no information is counted twice. The track's rows wait for an interval that
  // the LDV covered; after one it did not, the track starts afresh from the INS.
  void dgps_update(const GnssFix& fix) {
    const double span = fix.t - last_update_t_;
    if (span > o_.max_interval_s + 1e-9) ++result_->outage_restarts;
    const bool trusted = track_trusted();
    if (!trusted) ++result_->ldv_rows_skipped;
    take_hold_variance();
    if (trusted && try_update(fix, true)) return;
    // Without the track's rows: an untrusted track, or one the gate refused. The track starts
    // afresh from the INS. A fix the INS alone accepts was refused for the track's sake: what the
    // LDV's model lacks (a lever arm, a delay) has built up in it.
    if (try_update(fix, false)) {
      if (trusted) ++result_->ldv_rows_rejected;
      start_track_at_ins(fix.sigma_enu.z() * fix.sigma_enu.z());
      first_refused_t_.reset();
      return;
    }
    if (!first_refused_t_) first_refused_t_ = fix.t;
    if (fix.t - *first_refused_t_ > kLostAfterS) restart_from(fix);
  }

  // Every fix refused for kLostAfterS: the filter has lost the DGPS (its errors grew past what
  // its covariance says, e.g. from an LDV unlike its model). Take the position from the fix,
  // reopen the covariance (see the header), and go on; the calibration says so.
  void restart_from(const GnssFix& fix) {
    NavState st = ins_.state();
    const Geodetic imu = displace(fix.pos, -(st.q_b_n * antenna_b_));
    st.pos.lat = imu.lat;
    st.pos.lon = imu.lon;
    ins_.set_state(st);
    VecX reopened = VecX::Constant(layout_.n, -1.0);  // the new variance, where one is reopened
    reopened.segment<3>(kAttitude) = prior_.segment<3>(kAttitude);
    reopened(kPosition) = fix.sigma_enu.x() * fix.sigma_enu.x();
    reopened(kPosition + 1) = fix.sigma_enu.y() * fix.sigma_enu.y();
    reopened.segment<2>(kVelocity).setConstant(kRestartVelocityVar);
    reopened.segment<3>(kGyroBias) = prior_.segment<3>(kGyroBias);
    reopened.segment<2>(kAccelBias) = prior_.segment<2>(kAccelBias);
    for (int k = kCount; k < layout_.track; ++k)
      reopened(k) = std::min(prior_(k), P_(k, k) * kRestartParameterWidening * kRestartParameterWidening);
    for (int k = 0; k < layout_.track; ++k) {
      if (reopened(k) < 0.0) continue;
      P_.row(k).setZero();
      P_.col(k).setZero();
      P_(k, k) = reopened(k);
    }
    start_track_at_ins(fix.sigma_enu.z() * fix.sigma_enu.z());
    ++result_->restarts;
    first_refused_t_.reset();
    last_update_t_ = fix.t;
  }

  // Rows: the INS position minus the DGPS fix (east, north), and the LDV track's position minus
  // the same fix (east, north, up). Both share the fix's noise, and the fix's noise is white, so
  // R is exact and no information is counted twice. False when the gate refuses the fix.
  bool try_update(const GnssFix& fix, bool with_ldv) {
    const int rows = with_ldv ? 5 : 2;
    MatX H = MatX::Zero(rows, layout_.n);
    VecX z(rows);
    MatX R = MatX::Zero(rows, rows);
    const Vec3 sg = fix.sigma_enu.cwiseAbs2();
    const int ip = 0, il = 2;
    // The fix holds the position of fix.t, up to an IMU interval ago: the INS and the track are
    // taken back to it along their velocities.
    const double lag = ins_.state().t - fix.t;
    // The fix is of the antenna, C l from the IMU: with the attitude's error phi, C l moves by
    // (C l) x phi, and with the lever arm's (truth minus assumed) by -C dl.
    const Mat3 C = ins_.state().q_b_n.toRotationMatrix();
    const Vec3 antenna_n = C * antenna_b_;
    const Mat3 antenna_attitude = skew(antenna_n);
    // With a Gauss-Markov DGPS error the fix is the truth plus it plus a white floor: the
    // estimate is taken out, its error is a state (H = -I), R holds the floor only.
    const bool markov = layout_.gnss >= 0;
    const Vec3 white = markov ? Vec3(sg * kWhiteShare * kWhiteShare) : sg;
    z.segment<2>(ip) = enu_offset(fix.pos, ins_.state().pos).head<2>() + antenna_n.head<2>() - ins_.state().v_n.head<2>() * lag +
                       gnss_error_.head<2>();
    for (int k = 0; k < 2; ++k) {
      H(ip + k, kPosition + k) = 1.0;
      if (markov) H(ip + k, layout_.gnss + k) = -1.0;
      R(ip + k, ip + k) = white[k];
    }
    H.block(ip, kAttitude, 2, 3) = antenna_attitude.topRows<2>();
    if (layout_.antenna >= 0) H.block(ip, layout_.antenna, 2, 3) = -C.topRows<2>();
    if (with_ldv) {
      // The track is where its last sample left it, which may be before or after the fix.
      z.segment<3>(il) = enu_offset(fix.pos, track_.position()) + antenna_n - track_.prev_v * (track_.prev_t - fix.t) + gnss_error_;
      H.block(il, kAttitude, 3, 3) = antenna_attitude;
      if (layout_.antenna >= 0) H.block(il, layout_.antenna, 3, 3) = -C;
      for (int k = 0; k < 3; ++k) {
        H(il + k, layout_.track + k) = 1.0;
        if (markov) H(il + k, layout_.gnss + k) = -1.0;
        R(il + k, il + k) = white[k] + kTrackModelVar;
        if (k < 2) R(ip + k, il + k) = R(il + k, ip + k) = white[k];
      }
    }
    if (markov) gnss_var_ = sg;  // the Gauss-Markov process's variance: the fixes' own
    const MatX S_ins = H.topRows<2>() * P_ * H.topRows<2>().transpose() + R.topLeftCorner<2, 2>();
    if (!update_with(H, z, R, fix.t, with_ldv)) {
      if (!with_ldv) ++result_->rejected_fixes;
      return false;
    }
    track_whiteness(fix.t, Eigen::Vector2d(z(ip) / std::sqrt(S_ins(0, 0)), z(ip + 1) / std::sqrt(S_ins(1, 1))));
    return true;
  }

  // During a DGPS outage (navigation only): the INS and the LDV's track are at one point, so their
  // difference is measured with almost no noise. It keeps the INS's velocity, and with it its
  // attitude (the transport rate carries a velocity error into the attitude), as good as the
  // LDV's, and the track, which takes its attitude from the INS, with it.
  void bridge_update(double t) {
    if (!track_trusted()) return;
    MatX H = MatX::Zero(2, layout_.n);
    const VecX z = enu_offset(track_.position(), ins_.state().pos).head<2>();
    for (int k = 0; k < 2; ++k) {
      H(k, kPosition + k) = 1.0;
      H(k, layout_.track + k) = -1.0;
    }
    const MatX R = MatX::Identity(2, 2) * (2.0 * kTrackModelVar);
    take_hold_variance();
    if (update_with(H, z, R, t, true)) ++result_->bridge_updates;
  }

  // Whether the LDV covered the interval since the last update (no hold longer than allowed).
  bool track_trusted() const { return track_.has_prev && track_.longest_hold <= o_.max_ldv_hold_s; }

  // What the holds since the last update may have missed goes into the track's covariance, once.
  void take_hold_variance() {
    P_.block<3, 3>(layout_.track, layout_.track).diagonal().array() += track_.hold_variance;
    track_.hold_variance = 0.0;
  }

  // One Kalman update, gated on the normalized innovation squared; false when the gate refuses it.
  bool update_with(const MatX& H, const VecX& z, const MatX& R, double t, bool reanchor_track) {
    const int rows = static_cast<int>(z.size());
    const MatX PHt = P_ * H.transpose();
    const MatX S = H * PHt + R;
    const Eigen::LLT<MatX> llt(S);
    const double nis = z.dot(llt.solve(z));
    CalibrationEpoch epoch;
    epoch.t = t;
    epoch.nis = nis;
    epoch.rows = rows;
    if (nis > chi_square_quantile(rows, o_.gate_sigma)) {
      epoch.accepted = false;
      record(epoch);
      return false;
    }
    store_smoother_step(P_);
    const MatX K = llt.solve(PHt.transpose()).transpose();
    const VecX x = K * z;
    const MatX IKH = MatX::Identity(layout_.n, layout_.n) - K * H;
    P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
    P_ = 0.5 * (P_ + P_.transpose());
    apply(x);
    if (o_.smoother) {
      corrections_.push_back(x);
      assumed_at_update_.push_back(sensor_->values());
      last_posterior_ = P_;
      transition_since_update_.setIdentity();
    }
    ++result_->updates;
    if (reanchor_track) {
      ++result_->ldv_updates;
      track_.reanchor(track_.position());
    }
    last_update_t_ = t;
    record(epoch);
    return true;
  }

  void apply(const VecX& x) {
    NavState st = ins_.state();
    st.q_b_n = (quat_from_rotvec(x.segment<3>(kAttitude)) * st.q_b_n).normalized();
    st.v_n.head<2>() -= x.segment<2>(kVelocity);
    st.pos = displace(st.pos, -Vec3(x(kPosition), x(kPosition + 1), 0.0));
    ins_.set_state(st);
    gyro_bias_ += x.segment<3>(kGyroBias);
    accel_bias_.head<2>() += x.segment<2>(kAccelBias);
    sensor_->correct(x.segment(layout_.sensor, layout_.sensor_states));
    if (layout_.antenna >= 0) antenna_b_ += x.segment<3>(layout_.antenna);
    if (layout_.gnss >= 0) gnss_error_ += x.segment<3>(layout_.gnss);
    track_.moved -= x.segment<3>(layout_.track);
  }

  // Pairs of consecutive accepted updates (one update interval apart) into the innovations'
  // lag-one autocorrelation.
  void track_whiteness(double t, const Eigen::Vector2d& e) {
    if (last_innovation_ && t - last_innovation_->first < 1.5 * o_.update_interval_s) {
      innovation_products_ += e.dot(last_innovation_->second);
      innovation_squares_ += 0.5 * (e.squaredNorm() + last_innovation_->second.squaredNorm());
      result_->innovation_pairs += 1;
      result_->innovation_autocorrelation = innovation_squares_ > 0.0 ? innovation_products_ / innovation_squares_ : 0.0;
    }
    last_innovation_ = {t, e};
  }

  double sigma(int i) const { return i >= 0 ? std::sqrt(P_(i, i)) : 0.0; }

  VecX sensor_sigma() const { return P_.diagonal().segment(layout_.sensor, layout_.sensor_states).cwiseSqrt(); }

  void record(CalibrationEpoch& e) {
    sensor_->record(sensor_sigma(), e);
    result_->series.push_back(e);
    publish();
  }

  void publish() {
    CalibrationResult& r = *result_;
    sensor_->publish(sensor_->values(), sensor_sigma(), false, r);
    r.gnss_antenna_b = antenna_b_;
    r.gnss_error = gnss_error_;
    if (layout_.antenna >= 0)
      r.sigma_gnss_antenna = Vec3(sigma(layout_.antenna), sigma(layout_.antenna + 1), sigma(layout_.antenna + 2));
    r.gyro_bias = gyro_bias_;
    r.accel_bias = accel_bias_;
    r.sigma_gyro_bias = Vec3(sigma(kGyroBias), sigma(kGyroBias + 1), sigma(kGyroBias + 2));
    r.sigma_accel_bias = Eigen::Vector2d(sigma(kAccelBias), sigma(kAccelBias + 1));
  }

  CalibrationOptions o_;
  std::unique_ptr<TrackSensor> sensor_;
  Layout layout_;
  Strapdown ins_;
  VerticalReference vertical_;
  const std::vector<GnssFix>& fixes_;
  std::size_t next_fix_ = 0;
  std::shared_ptr<CalibrationResult> result_;

  Vec3 gyro_bias_, accel_bias_;
  Vec3 antenna_b_;  // the GNSS antenna from the IMU in b, as assumed
  Vec3 gnss_error_ = Vec3::Zero();  // m, ENU: the Gauss-Markov DGPS error as estimated
  Vec3 gnss_var_;                   // m^2: its variance, the fixes' sigma squared
  // The whiteness of the innovations: the last accepted update's normalized INS rows, and sums.
  std::optional<std::pair<double, Eigen::Vector2d>> last_innovation_;
  double innovation_products_ = 0.0, innovation_squares_ = 0.0;
  MatX scratch_;  // propagate_covariance's Phi P, kept to spare an allocation every 0.1 s
  NavState output_;  // with report_track: the INS state at the track's position
  MatX P_;
  VecX prior_;  // P's diagonal at the start: what a restart reopens to

  double maneuver_t_ = 0.0, maneuver_yaw_ = 0.0, maneuver_speed_ = 0.0;

  // The smoother's store, one entry per accepted update (gains_ and residuals_ one fewer).
  std::vector<VecX> corrections_;
  std::vector<VecX> assumed_at_update_;  // the sensor's values()
  std::vector<MatX> gains_, residuals_;
  MatX last_posterior_;
  MatX transition_since_update_;
  Vec3 cov_force_ = Vec3::Zero();
  double cov_elapsed_ = 0.0;

  double last_update_t_ = 0.0;
  std::optional<double> first_refused_t_;  // the first fix refused since the last accepted one
  LdvTrack track_;
};

}  // namespace

NavigatorFactory ldv_calibration_navigator(const std::filesystem::path& dir, const CalibrationOptions& o,
                                           std::shared_ptr<CalibrationResult> result) {
  return [dir, o, result](const AlignmentResult& a, const DriveReferences& refs) {
    return std::make_unique<LdvCalibrationFilter>(dir, a, refs, o, result);
  };
}

}  // namespace ldvrig::nav
