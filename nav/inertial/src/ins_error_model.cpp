#include "ldvrig/nav/inertial/ins_error_model.hpp"

#include <cmath>
#include <numbers>

namespace ldvrig::nav {

using namespace ins_state;

Mat12 ins_error_dynamics(const NavState& s, const Vec3& f_n) {
  const Radii r = radii_of_curvature(s.pos.lat);
  const double rm = r.meridian + s.pos.h, rn = r.normal + s.pos.h;
  const double sl = std::sin(s.pos.lat), cl = std::cos(s.pos.lat), tl = std::tan(s.pos.lat);
  const double w = wgs84::kEarthRate;
  const Vec3& v = s.v_n;
  const Vec3 w_ie = earth_rate_n(s.pos.lat);
  const Vec3 w_en = transport_rate_n(s.pos, v);
  const Mat3 C = s.q_b_n.toRotationMatrix();

  // Sensitivities of the frame rates to the velocity and north position errors.
  const Vec3 den_dve(0.0, 1.0 / rn, tl / rn);
  const Vec3 den_dvn(-1.0 / rm, 0.0, 0.0);
  const Vec3 die_dpn = Vec3(0.0, -w * sl, w * cl) / rm;
  const Vec3 den_dpn = Vec3(0.0, 0.0, v.x() / (rn * cl * cl)) / rm;

  Mat12 F = Mat12::Zero();
  F.block<3, 3>(kAttitude, kAttitude) = -skew(w_ie + w_en);
  F.block<3, 1>(kAttitude, kVelocity) = den_dve;
  F.block<3, 1>(kAttitude, kVelocity + 1) = den_dvn;
  F.block<3, 1>(kAttitude, kPosition + 1) = die_dpn + den_dpn;
  F.block<3, 3>(kAttitude, kGyroBias) = -C;

  const Mat3 fx = skew(f_n);
  const Vec3 wc = 2.0 * w_ie + w_en;
  F.block<2, 3>(kVelocity, kAttitude) = fx.topRows<2>();
  F.block<2, 2>(kVelocity, kAccelBias) = C.topLeftCorner<2, 2>();
  // -(wc x dv) with dv = (dvE, dvN, 0), and -(d(wc) x v) from the error of the rates.
  const Mat3 wcx = skew(wc);
  const Vec3 col_e = -wcx.col(0) - den_dve.cross(v);
  const Vec3 col_n = -wcx.col(1) - den_dvn.cross(v);
  const Vec3 col_pn = -(2.0 * die_dpn + den_dpn).cross(v);
  F.block<2, 1>(kVelocity, kVelocity) = col_e.head<2>();
  F.block<2, 1>(kVelocity, kVelocity + 1) = col_n.head<2>();
  F.block<2, 1>(kVelocity, kPosition + 1) = col_pn.head<2>();

  F(kPosition, kVelocity) = 1.0;
  F(kPosition + 1, kVelocity + 1) = 1.0;
  return F;
}

Mat12 ins_process_noise(const ImuSpec& spec, double dt) {
  constexpr double kDeg = std::numbers::pi / 180.0, kUg = 1e-6 * 9.80665;
  const double arw = spec.arw_deg_rth * kDeg / 60.0, vrw = spec.vrw_ug_rthz * kUg;
  const double gyro_bi = spec.gyro_bias_instability_deg_h * kDeg / 3600.0, accel_bi = spec.accel_bias_instability_ug * kUg;
  const double per_s = 2.0 / spec.bias_correlation_s;
  Mat12 Q = Mat12::Zero();
  Q.block<3, 3>(kAttitude, kAttitude).diagonal().setConstant(arw * arw * dt);
  Q.block<2, 2>(kVelocity, kVelocity).diagonal().setConstant(vrw * vrw * dt);
  Q.block<3, 3>(kGyroBias, kGyroBias).diagonal().setConstant(gyro_bi * gyro_bi * per_s * dt);
  Q.block<2, 2>(kAccelBias, kAccelBias).diagonal().setConstant(accel_bi * accel_bi * per_s * dt);
  return Q;
}

}  // namespace ldvrig::nav
