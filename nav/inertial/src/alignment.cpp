#include "ldvrig/nav/inertial/alignment.hpp"

#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ldvrig/nav/inertial/chi_square.hpp"

namespace ldvrig::nav {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kStandardGravity = 9.80665;

Mat3 triad(const Vec3& a, const Vec3& b) {
  const Vec3 u1 = a.normalized();
  const Vec3 u2 = a.cross(b).normalized();
  Mat3 m;
  m << u1, u2, u1.cross(u2);
  return m;
}

// The fine-alignment filter: attitude error (3), velocity error (3), gyro bias (3), accelerometer
// bias (3), in the psi-angle form with C_b_n(computed) = (I - phi x) C_b_n(true).
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
}  // namespace

Quat coarse_alignment(const Vec3& f_b, const Vec3& w_b, double lat) {
  const Vec3 f_n(0.0, 0.0, normal_gravity(lat, 0.0));
  const Vec3 w_n = earth_rate_n(lat);
  const Mat3 C_b_n = triad(f_n, w_n) * triad(f_b, w_b).transpose();
  return Quat(C_b_n).normalized();
}

namespace {

constexpr double kMotionAccel = 0.02;       // m/s^2: a second's mean specific force this far from the coarse period's moved
constexpr double kMotionRate = 0.1 * kDeg;  // rad/s: the same for the rate
constexpr double kMotionLookBackS = 10.0;   // how far before the refused ZUPTs the increments are searched

struct FineAlignment {
  AlignmentResult result;
  std::optional<double> refused_from_t;  // the first of motion_zupts refused ZUPTs in a row
};

// The fine alignment over samples[0, end): ZUPTs every zupt_interval_s, each gated; it stops at
// motion_zupts refused in a row.
FineAlignment fine_alignment(const std::vector<ImuSample>& samples, std::size_t end, const NavState& start,
                             const AlignmentOptions& o) {
  const double gyro_bias_sd = std::max(o.imu.gyro_bias_deg_h, 1e-4) * kDeg / 3600.0;
  const double accel_bias_sd = std::max(o.imu.accel_bias_ug, 1.0) * 1e-6 * kStandardGravity;
  const double arw = o.imu.arw_deg_rth * kDeg / 60.0;
  const double vrw = o.imu.vrw_ug_rthz * 1e-6 * kStandardGravity;
  Vec12 p0;
  p0 << Vec3(0.5, 0.5, 3.0) * kDeg, Vec3::Constant(0.01), Vec3::Constant(3.0 * gyro_bias_sd),
      Vec3::Constant(3.0 * accel_bias_sd);
  Mat12 P = p0.cwiseAbs2().asDiagonal();
  const double r = o.zupt_sigma_mps * o.zupt_sigma_mps;
  const double gate = chi_square_quantile(3, o.gate_sigma);

  FineAlignment out;
  Strapdown ins(start);
  Vec3 gyro_bias = Vec3::Zero(), accel_bias = Vec3::Zero();
  const Vec3 w_ie = earth_rate_n(start.pos.lat);
  double last_update = start.t;
  int refused_in_a_row = 0;
  for (std::size_t i = 0; i < end; ++i) {
    const ImuSample& raw = samples[i];
    const double dt = raw.t - ins.state().t;
    const ImuSample s = without_biases(raw, gyro_bias, accel_bias, dt);
    ins.update(s);
    NavState st = ins.state();
    st.pos = start.pos;  // it stands still: position is known
    ins.set_state(st);

    const Mat3 C = st.q_b_n.toRotationMatrix();
    const Vec3 f_n = C * s.dv / dt;
    Mat12 F = Mat12::Zero();
    F.block<3, 3>(0, 0) = -skew(w_ie);
    F.block<3, 3>(0, 6) = -C;
    F.block<3, 3>(3, 0) = skew(f_n);
    F.block<3, 3>(3, 3) = -2.0 * skew(w_ie);
    F.block<3, 3>(3, 9) = C;
    const Mat12 Phi = Mat12::Identity() + F * dt;
    P = Phi * P * Phi.transpose();
    P.block<3, 3>(0, 0).diagonal().array() += arw * arw * dt;
    P.block<3, 3>(3, 3).diagonal().array() += vrw * vrw * dt;

    if (st.t - last_update < o.zupt_interval_s - 1e-9) continue;
    last_update = st.t;
    // z = v (the truth is zero); H = [0 I 0 0]; Joseph form keeps P symmetric and positive.
    Eigen::Matrix<double, 3, 12> H = Eigen::Matrix<double, 3, 12>::Zero();
    H.block<3, 3>(0, 3).setIdentity();
    const Mat3 S = H * P * H.transpose() + r * Mat3::Identity();
    if (st.v_n.dot(S.ldlt().solve(st.v_n)) > gate) {
      ++out.result.refused_zupts;
      if (++refused_in_a_row == 1) out.refused_from_t = st.t;
      if (refused_in_a_row >= o.motion_zupts) return out;
      continue;
    }
    refused_in_a_row = 0;
    out.refused_from_t.reset();
    const Eigen::Matrix<double, 12, 3> K = P * H.transpose() * S.inverse();
    const Vec12 x = K * st.v_n;
    const Mat12 IKH = Mat12::Identity() - K * H;
    P = IKH * P * IKH.transpose() + r * K * K.transpose();
    // Closed loop: C_true = R(phi) C_computed; the biases go into the compensation.
    st.q_b_n = (quat_from_rotvec(x.segment<3>(0)) * st.q_b_n).normalized();
    st.v_n -= x.segment<3>(3);
    gyro_bias += x.segment<3>(6);
    accel_bias += x.segment<3>(9);
    ins.set_state(st);
  }
  out.refused_from_t.reset();  // refused at the very end, fewer than motion_zupts: not motion
  AlignmentResult& a = out.result;
  a.state = ins.state();
  a.state.v_n.setZero();
  a.history = ins.history();
  a.gyro_bias = gyro_bias;
  a.accel_bias = accel_bias;
  a.attitude_sigma = P.diagonal().head<3>().cwiseSqrt();
  a.covariance = P;
  return out;
}

// Where the motion that the ZUPTs refused began: the start of the first second, within
// kMotionLookBackS before them, whose mean specific force or rate leaves the coarse period's.
double motion_start(const std::vector<ImuSample>& samples, double refused_t, const Vec3& f_ref, const Vec3& w_ref) {
  const double from_t = refused_t - kMotionLookBackS;
  std::size_t i = 0;
  while (i < samples.size() && samples[i].t <= from_t) ++i;
  while (i < samples.size() && samples[i].t <= refused_t) {
    const double window_start = samples[i - (i > 0 ? 1 : 0)].t;
    Vec3 dv = Vec3::Zero(), dtheta = Vec3::Zero();
    std::size_t j = i;
    for (; j < samples.size() && samples[j].t <= window_start + 1.0; ++j) {
      dv += samples[j].dv;
      dtheta += samples[j].dtheta;
    }
    const double span = samples[j - 1].t - window_start;
    if (span > 0.0 && ((dv / span - f_ref).norm() > kMotionAccel || (dtheta / span - w_ref).norm() > kMotionRate)) return window_start;
    i = j;
  }
  // The increments show nothing: the motion began about when the ZUPTs noticed it.
  return refused_t - 1.0;
}

// 59.7, 0.0003: the figures of a message.
std::string figure(double v) {
  std::ostringstream o;
  o << std::setprecision(std::abs(v) >= 1.0 ? 6 : 2) << v;
  return o.str();
}

void check_biases(const AlignmentResult& a, const AlignmentOptions& o) {
  const double gyro_limit = o.max_bias_factor * std::max(o.imu.gyro_bias_deg_h, 1e-4);
  const double accel_limit = o.max_bias_factor * std::max(o.imu.accel_bias_ug, 1.0);
  const char* axes = "xyz";
  for (int k = 0; k < 3; ++k) {
    const double gyro = a.gyro_bias[k] * 3600.0 / kDeg, accel = a.accel_bias[k] / (1e-6 * kStandardGravity);
    const auto fail = [&](const std::string& what) {
      throw AlignmentError("the alignment estimated " + what + ": the vehicle moved in the static period (give the static_s " +
                           "it really stood for) or the IMU is not the one specified");
    };
    if (std::abs(gyro) > gyro_limit)
      fail("a gyro bias of " + figure(gyro) + " deg/h on " + axes[k] + ", beyond " + figure(gyro_limit) + " deg/h (" +
           figure(o.max_bias_factor) + " times the specification's)");
    if (std::abs(accel) > accel_limit)
      fail("an accelerometer bias of " + figure(accel) + " ug on " + axes[k] + ", beyond " + figure(accel_limit) + " ug (" +
           figure(o.max_bias_factor) + " times the specification's)");
  }
}

}  // namespace

AlignmentResult align_static(const std::vector<ImuSample>& samples, const Geodetic& position,
                             const AlignmentOptions& o) {
  if (samples.size() < 2) throw std::invalid_argument("alignment needs IMU data over the static period");
  const double t0 = samples.front().t - (samples[1].t - samples[0].t);
  Vec3 sum_dv = Vec3::Zero(), sum_dtheta = Vec3::Zero();
  double coarse_end = t0;
  for (const ImuSample& s : samples) {
    if (s.t - t0 > o.coarse_s) break;
    sum_dv += s.dv;
    sum_dtheta += s.dtheta;
    coarse_end = s.t;
  }
  if (coarse_end <= t0) throw std::invalid_argument("alignment: no IMU data in the coarse period");
  const double span = coarse_end - t0;

  NavState start;
  start.t = t0;
  start.pos = position;
  start.q_b_n = coarse_alignment(sum_dv / span, sum_dtheta / span, position.lat);

  FineAlignment fine = fine_alignment(samples, samples.size(), start, o);
  // Cut where it moved, and again should the shorter period refuse ZUPTs too.
  while (fine.refused_from_t) {
    const double moved_t = motion_start(samples, *fine.refused_from_t, sum_dv / span, sum_dtheta / span);
    if (moved_t - t0 < o.min_static_s)
      throw AlignmentError("the vehicle moved " + figure(moved_t - t0) + " s into the static period (the zero-velocity " +
                           "updates refused from " + figure(*fine.refused_from_t) + " s on), less than the " +
                           figure(o.min_static_s) + " s an alignment needs: give the static_s it really stood for");
    std::size_t end = 0;
    while (end < samples.size() && samples[end].t <= moved_t + 1e-9) ++end;
    fine = fine_alignment(samples, end, start, o);
    fine.result.motion_t = moved_t;
  }
  check_biases(fine.result, o);
  return fine.result;
}

}  // namespace ldvrig::nav
