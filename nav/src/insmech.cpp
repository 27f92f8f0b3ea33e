#include "ldvrig/nav/insmech.hpp"

#include <cmath>

namespace ldvrig::nav {

// earth_rate_n, transport_rate_n and normal_gravity from one sine and cosine of the latitude.
FrameRates frame_rates(const Geodetic& p, const Vec3& v_n) {
  const double s = std::sin(p.lat), c = std::cos(p.lat);
  const EllipsoidAt e = ellipsoid_at(s, p.h);
  const double rn = e.radii.normal + p.h;
  return {Vec3(0.0, wgs84::kEarthRate * c, wgs84::kEarthRate * s),
          Vec3(-v_n.y() / (e.radii.meridian + p.h), v_n.x() / rn, v_n.x() * (s / c) / rn), Vec3(0.0, 0.0, -e.gravity), v_n};
}

FrameRates extrapolated_mid_rates(const NavState& last, const NavState& before_last) {
  const Geodetic p{1.5 * last.pos.lat - 0.5 * before_last.pos.lat, 1.5 * last.pos.lon - 0.5 * before_last.pos.lon,
                   1.5 * last.pos.h - 0.5 * before_last.pos.h};
  return frame_rates(p, 1.5 * last.v_n - 0.5 * before_last.v_n);
}

FrameRates interpolated_mid_rates(const NavState& a, const NavState& b) {
  const Geodetic p{0.5 * (a.pos.lat + b.pos.lat), 0.5 * (a.pos.lon + b.pos.lon), 0.5 * (a.pos.h + b.pos.h)};
  return frame_rates(p, 0.5 * (a.v_n + b.v_n));
}

Vec3 coned_rotation(const ImuSample& prev, const ImuSample& cur) {
  return cur.dtheta + prev.dtheta.cross(cur.dtheta) / 12.0;
}

Vec3 sculled_velocity(const ImuSample& prev, const ImuSample& cur) {
  return cur.dv + 0.5 * cur.dtheta.cross(cur.dv) +
         (prev.dtheta.cross(cur.dv) + prev.dv.cross(cur.dtheta)) / 12.0;
}

Vec3 velocity_update(const NavState& last, const FrameRates& mid, const Vec3& dv_b, double dt) {
  const Vec3 zeta = (mid.omega_ie_n + mid.omega_en_n) * dt;
  const Vec3 dv_sf = (Mat3::Identity() - 0.5 * skew(zeta)) * (last.q_b_n * dv_b);
  const Vec3 dv_gcor = (mid.gravity_n - (2.0 * mid.omega_ie_n + mid.omega_en_n).cross(mid.v_n)) * dt;
  return last.v_n + dv_sf + dv_gcor;
}

Geodetic position_update(const Geodetic& p, const Vec3& v_prev, const Vec3& v_cur, double dt) {
  Geodetic out;
  out.h = p.h + 0.5 * (v_prev.z() + v_cur.z()) * dt;
  const double h_mid = 0.5 * (p.h + out.h);
  const double sin0 = std::sin(p.lat), cos0 = std::cos(p.lat);
  const Radii r0 = radii_of_curvature_from_sin(sin0);
  out.lat = p.lat + 0.5 * (v_prev.y() + v_cur.y()) * dt / (r0.meridian + h_mid);
  // The mid latitude's sine and cosine by the angle sum: d is at most microradians in an epoch,
  // where cos d = 1 - d^2/2 and sin d = d - d^3/6 are exact in double; one sincos instead of two.
  const double d = 0.5 * (out.lat - p.lat);
  const double cos_d = 1.0 - 0.5 * d * d, sin_d = d - d * d * d / 6.0;
  const double sin_mid = sin0 * cos_d + cos0 * sin_d, cos_mid = cos0 * cos_d - sin0 * sin_d;
  const Radii rm = radii_of_curvature_from_sin(sin_mid);
  out.lon = p.lon + 0.5 * (v_prev.x() + v_cur.x()) * dt / ((rm.normal + h_mid) * cos_mid);
  return out;
}

Quat attitude_update(const Quat& q_b_n, const Vec3& body_rotation, const FrameRates& mid, double dt) {
  const Vec3 zeta = (mid.omega_ie_n + mid.omega_en_n) * dt;
  Quat q = quat_from_rotvec(-zeta) * q_b_n * quat_from_rotvec(body_rotation);
  q.normalize();
  return q;
}

ImuSample without_biases(const ImuSample& s, const Vec3& gyro_bias, const Vec3& accel_bias, double dt) {
  return {s.t, s.dtheta - gyro_bias * dt, s.dv - accel_bias * dt};
}

Strapdown::Strapdown(const NavState& initial, const ImuSample& prev_sample)
    : cur_(initial), prev_(initial), prev_sample_(prev_sample) {}

void Strapdown::update(const ImuSample& sample) {
  const double dt = sample.t - cur_.t;
  const FrameRates mid_v = extrapolated_mid_rates(cur_, prev_);
  NavState next;
  next.t = sample.t;
  next.v_n = velocity_update(cur_, mid_v, sculled_velocity(prev_sample_, sample), dt);
  next.pos = position_update(cur_.pos, cur_.v_n, next.v_n, dt);
  next.q_b_n = attitude_update(cur_.q_b_n, coned_rotation(prev_sample_, sample), interpolated_mid_rates(cur_, next), dt);
  prev_ = cur_;
  cur_ = next;
  prev_sample_ = sample;
}

}  // namespace ldvrig::nav
