#include "ldvrig/nav/inertial/insmech.hpp"

#include <cmath>

namespace ldvrig::nav {

// earth_rate_n, transport_rate_n and normal_gravity from one sine and cosine of the latitude.
FrameRates frame_rates(const Geodetic& p, const LatitudeTerms& lat, const Vec3& v_n) {
  const double s = lat.sin, c = lat.cos;
  const EllipsoidAt e = ellipsoid_at(lat, p.h);
  const double rm = e.radii.meridian + p.h, rn = e.radii.normal + p.h;
  // One division for the three quotients: 1/rm, 1/rn and 1/(rn c) from 1/(rm rn c).
  const double inv = 1.0 / (rm * rn * c);
  return {Vec3(0.0, wgs84::kEarthRate * c, wgs84::kEarthRate * s),
          Vec3(-v_n.y() * (rn * c * inv), v_n.x() * (rm * c * inv), v_n.x() * s * (rm * inv)), Vec3(0.0, 0.0, -e.gravity), v_n};
}

FrameRates frame_rates(const Geodetic& p, const Vec3& v_n) { return frame_rates(p, latitude_terms(p.lat), v_n); }

FrameRates extrapolated_mid_rates(const NavState& last, const NavState& before_last, const LatitudeTerms& last_lat) {
  const double d = 0.5 * (last.pos.lat - before_last.pos.lat);
  const Geodetic p{last.pos.lat + d, wrap_longitude(last.pos.lon + 0.5 * longitude_difference(last.pos.lon, before_last.pos.lon)), 1.5 * last.pos.h - 0.5 * before_last.pos.h};
  return frame_rates(p, shifted(last_lat, last.pos.lat, d), 1.5 * last.v_n - 0.5 * before_last.v_n);
}

FrameRates extrapolated_mid_rates(const NavState& last, const NavState& before_last) {
  return extrapolated_mid_rates(last, before_last, latitude_terms(last.pos.lat));
}

FrameRates interpolated_mid_rates(const NavState& a, const NavState& b, const LatitudeTerms& a_lat) {
  const double d = 0.5 * (b.pos.lat - a.pos.lat);
  const Geodetic p{a.pos.lat + d, wrap_longitude(a.pos.lon + 0.5 * longitude_difference(b.pos.lon, a.pos.lon)), 0.5 * (a.pos.h + b.pos.h)};
  return frame_rates(p, shifted(a_lat, a.pos.lat, d), 0.5 * (a.v_n + b.v_n));
}

FrameRates interpolated_mid_rates(const NavState& a, const NavState& b) {
  return interpolated_mid_rates(a, b, latitude_terms(a.pos.lat));
}

Vec3 velocity_update(const NavState& last, const FrameRates& mid, const Vec3& dv_b, double dt) {
  const Vec3 zeta = (mid.omega_ie_n + mid.omega_en_n) * dt;
  const Vec3 dv_sf = (Mat3::Identity() - 0.5 * skew(zeta)) * (last.q_b_n * dv_b);
  const Vec3 dv_gcor = (mid.gravity_n - (2.0 * mid.omega_ie_n + mid.omega_en_n).cross(mid.v_n)) * dt;
  return last.v_n + dv_sf + dv_gcor;
}

Geodetic position_update(const Geodetic& p, const LatitudeTerms& p_lat, const Vec3& v_prev, const Vec3& v_cur, double dt) {
  Geodetic out;
  out.h = p.h + 0.5 * (v_prev.z() + v_cur.z()) * dt;
  const double h_mid = 0.5 * (p.h + out.h);
  const Radii r0 = radii_from_inverse_w(p_lat.inv_w);
  out.lat = p.lat + 0.5 * (v_prev.y() + v_cur.y()) * dt / (r0.meridian + h_mid);
  const LatitudeTerms mid = shifted(p_lat, p.lat, 0.5 * (out.lat - p.lat));
  const Radii rm = radii_from_inverse_w(mid.inv_w);
  out.lon = wrap_longitude(p.lon + 0.5 * (v_prev.x() + v_cur.x()) * dt / ((rm.normal + h_mid) * mid.cos));
  return out;
}

Geodetic position_update(const Geodetic& p, const Vec3& v_prev, const Vec3& v_cur, double dt) {
  return position_update(p, latitude_terms(p.lat), v_prev, v_cur, dt);
}

Quat attitude_update(const Quat& q_b_n, const Vec3& body_rotation, const FrameRates& mid, double dt) {
  const Vec3 zeta = (mid.omega_ie_n + mid.omega_en_n) * dt;
  Quat q = quat_from_rotvec(-zeta) * q_b_n * quat_from_rotvec(body_rotation);
  // A product of unit quaternions is off unit by a few 1e-16: one Newton step of 1/sqrt(n2)
  // leaves it off by their square, without the square root and the division of normalize().
  const double n2 = q.squaredNorm();
  if (std::abs(n2 - 1.0) < 1e-6) {
    q.coeffs() *= 1.5 - 0.5 * n2;
  } else {
    q.normalize();
  }
  return q;
}

Vec3 rate_over_ground_b(const ImuSample& s, double dt, const Quat& q_b_n, const FrameRates& f) {
  return s.dtheta / dt - q_b_n.conjugate() * (f.omega_ie_n + f.omega_en_n);
}

ImuSample without_biases(const ImuSample& s, const Vec3& gyro_bias, const Vec3& accel_bias, double dt) {
  return {s.t, s.dtheta - gyro_bias * dt, s.dv - accel_bias * dt};
}

Strapdown::Strapdown(const NavState& initial, const ConingSculling& history)
    : cur_(initial), prev_(initial), history_(history) {}

void Strapdown::update(const ImuSample& sample) {
  const double dt = sample.t - cur_.t;
  const LatitudeTerms& lat = lat_track_.at(cur_.pos.lat);
  const FrameRates mid_v = extrapolated_mid_rates(cur_, prev_, lat);
  NavState next;
  next.t = sample.t;
  next.v_n = velocity_update(cur_, mid_v, history_.sculled_velocity(sample), dt);
  next.pos = position_update(cur_.pos, lat, cur_.v_n, next.v_n, dt);
  next.q_b_n = attitude_update(cur_.q_b_n, history_.rotation(sample), interpolated_mid_rates(cur_, next, lat), dt);
  prev_ = cur_;
  cur_ = next;
  history_.push(sample);
}

}  // namespace ldvrig::nav
