#include "ldvrig/nav/simulator/inverse_mechanization.hpp"

namespace ldvrig::nav {

InverseMechanization::InverseMechanization(const NavState& initial) : cur_(initial), prev_(initial) {}

ImuSample InverseMechanization::next(const NavState& truth) {
  const double dt = truth.t - cur_.t;
  ImuSample s;
  s.t = truth.t;
  const ConingSculling::Weighted w = history_.weighted(truth.t);

  // Attitude: q_k = q(-zeta) q_{k-1} q(phi)  =>  q(phi) = (q(-zeta) q_{k-1})^-1 q_k.
  const FrameRates mid_att = interpolated_mid_rates(cur_, truth);
  const Vec3 zeta_att = (mid_att.omega_ie_n + mid_att.omega_en_n) * dt;
  const Quat body_q = (quat_from_rotvec(-zeta_att) * cur_.q_b_n).conjugate() * truth.q_b_n;
  const Vec3 phi = rotvec_from_quat(body_q);
  // phi = dtheta + w.dtheta x dtheta
  s.dtheta = (Mat3::Identity() + skew(w.dtheta)).lu().solve(phi);

  // Velocity: v_k = v_{k-1} + (I - zeta x / 2) C_b_n dv_b + dv_gcor.
  const FrameRates mid_v = extrapolated_mid_rates(cur_, prev_);
  const Vec3 zeta_v = (mid_v.omega_ie_n + mid_v.omega_en_n) * dt;
  const Vec3 dv_gcor = (mid_v.gravity_n - (2.0 * mid_v.omega_ie_n + mid_v.omega_en_n).cross(mid_v.v_n)) * dt;
  const Vec3 dv_sf_n = truth.v_n - cur_.v_n - dv_gcor;
  const Vec3 dv_b = cur_.q_b_n.conjugate() * (Mat3::Identity() - 0.5 * skew(zeta_v)).lu().solve(dv_sf_n);
  // dv_b = dv + dtheta x dv / 2 + w.dtheta x dv + w.dv x dtheta
  const Mat3 a = Mat3::Identity() + 0.5 * skew(s.dtheta) + skew(w.dtheta);
  s.dv = a.lu().solve(dv_b - w.dv.cross(s.dtheta));

  prev_ = cur_;
  cur_ = truth;
  history_.push(s);
  return s;
}

}  // namespace ldvrig::nav
