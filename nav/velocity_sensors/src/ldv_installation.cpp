#include "ldvrig/nav/velocity_sensors/ldv_installation.hpp"

namespace ldvrig::nav {

struct InstalledLdv::Frame {
  Vec2 v_yz;
  Vec3 v_m;
};

InstalledLdv::InstalledLdv(const LdvInstallation& ldv)
    : ldv_(ldv),
      model_(ldv.errors, ldv.theta_d),
      C_m_b_(rot_z(ldv.errors.phi_mz)),
      beam_plane_b_(C_m_b_ * Eigen::Vector3d(0.0, 1.0, 1.0).asDiagonal() * C_m_b_.transpose()),
      lateral_b_(Mat3::Identity() - beam_plane_b_) {}

InstalledLdv::Frame InstalledLdv::frame(const ProbeSpeeds& speeds) const {
  const Vec2 v_yz = model_.velocity_m(speeds);
  return {v_yz, Vec3(0.0, v_yz.x(), v_yz.y())};
}

// How fast the part of the body-frame velocity that the beams see changes, d(C_n_b v_n)/dt, in b;
// v_b: the LDV's velocity in b.
Vec3 InstalledLdv::body_velocity_rate_b(const Vec3& v_b, const Vec3& rate_b, const Vec3& accel_b) const {
  return beam_plane_b_ * (accel_b - rate_b.cross(v_b));
}

// The LDV point moves at v_imu + w x l, but the beams see only its Y_m-Z_m part, so only that
// part of w x l is removed. Across the beam plane the vehicle does not slip at its no-slip point r:
// there v_imu + w x r has no lateral part, so the IMU's lateral speed is that of -(w x r) (zero for
// an IMU on the rear axle). The output is delay_s old: add delay_s times the rate of change of the
// body-frame velocity.
Vec3 InstalledLdv::imu_velocity_b(const Vec3& v_b, const Vec3& rate_b, const Vec3& accel_b) const {
  return v_b - beam_plane_b_ * rate_b.cross(ldv_.lever_arm_b) - lateral_b_ * rate_b.cross(ldv_.no_slip_point_b) +
         ldv_.delay_s * body_velocity_rate_b(v_b, rate_b, accel_b);
}

Vec3 InstalledLdv::velocity_b(const ProbeSpeeds& speeds, const Vec3& rate_b, const Vec3& accel_b) const {
  return imu_velocity_b(C_m_b_ * frame(speeds).v_m, rate_b, accel_b);
}

Vec3 InstalledLdv::velocity_n(const ProbeSpeeds& speeds, const Mat3& C_b_n, const Vec3& rate_b, const Vec3& accel_n) const {
  return C_b_n * velocity_b(speeds, rate_b, C_b_n.transpose() * accel_n);
}

LdvVelocity InstalledLdv::velocity_with_jacobian(const ProbeSpeeds& speeds, const Mat3& C_b_n, const Vec3& rate_b,
                                                 const Vec3& accel_n) const {
  const Frame f = frame(speeds);
  const Mat3 C_m_n = C_b_n * C_m_b_;
  const Vec3 v_b = C_m_b_ * f.v_m, accel_b = C_b_n.transpose() * accel_n;
  LdvVelocity out;
  out.v_n = C_b_n * imu_velocity_b(v_b, rate_b, accel_b);
  LdvVelocityJacobian& j = out.jacobian;
  j.attitude = skew(out.v_n);
  j.phi_mz = C_m_n * f.v_m.cross(Vec3::UnitZ());
  Eigen::Matrix<double, 3, 2> ct = Eigen::Matrix<double, 3, 2>::Zero();
  ct.bottomRows<2>() = model_.c_theta(f.v_yz);
  j.dtheta = C_m_n * ct;
  j.scale = C_m_n * f.v_m;
  j.lever_arm = C_b_n * beam_plane_b_ * skew(rate_b);
  j.delay = -(C_b_n * body_velocity_rate_b(v_b, rate_b, accel_b));
  return out;
}

}  // namespace ldvrig::nav
