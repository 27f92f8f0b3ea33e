#include "ldvrig/nav/ldv_installation.hpp"

namespace ldvrig::nav {

namespace {
// The LDV's own velocity in m, and m's attitude in n.
struct LdvFrame {
  Vec2 v_yz;
  Vec3 v_m;
  Mat3 C_m_n;
};

LdvFrame ldv_frame(const LdvInstallation& ldv, const ProbeSpeeds& speeds, const Mat3& C_b_n) {
  const Vec2 v_yz = LdvModel(ldv.errors, ldv.theta_d).velocity_m(speeds);
  return {v_yz, Vec3(0.0, v_yz.x(), v_yz.y()), C_b_n * rot_z(ldv.errors.phi_mz)};
}


// The part of b-frame vectors that the beams see: the Y_m-Z_m plane, in b.
Mat3 in_beam_plane_b(const LdvInstallation& ldv) {
  const Mat3 C_m_b = rot_z(ldv.errors.phi_mz);
  return C_m_b * Eigen::Vector3d(0.0, 1.0, 1.0).asDiagonal() * C_m_b.transpose();
}

// How fast the part of the body-frame velocity that the beams see changes, d(C_n_b v_n)/dt, in n.
Vec3 body_velocity_rate_n(const LdvInstallation& ldv, const LdvFrame& f, const Mat3& C_b_n, const Vec3& rate_b,
                          const Vec3& accel_n) {
  const Mat3 C_m_b = C_b_n.transpose() * f.C_m_n;
  return C_b_n * in_beam_plane_b(ldv) * (C_b_n.transpose() * accel_n - rate_b.cross(C_m_b * f.v_m));
}

// The LDV point moves at v_imu + w x l, but the beams see only its Y_m-Z_m part: the IMU's own
// lateral speed is zero (no side slip), so only that part of w x l is removed. The output is
// delay_s old: add delay_s times the rate of change of the body-frame velocity.
Vec3 imu_velocity(const LdvInstallation& ldv, const LdvFrame& f, const Mat3& C_b_n, const Vec3& rate_b,
                  const Vec3& accel_n) {
  return f.C_m_n * f.v_m - C_b_n * in_beam_plane_b(ldv) * rate_b.cross(ldv.lever_arm_b) +
         ldv.delay_s * body_velocity_rate_n(ldv, f, C_b_n, rate_b, accel_n);
}
}  // namespace

Vec3 ldv_velocity_n(const LdvInstallation& ldv, const ProbeSpeeds& speeds, const Mat3& C_b_n, const Vec3& rate_b,
                    const Vec3& accel_n) {
  return imu_velocity(ldv, ldv_frame(ldv, speeds, C_b_n), C_b_n, rate_b, accel_n);
}

LdvVelocity ldv_velocity_with_jacobian(const LdvInstallation& ldv, const ProbeSpeeds& speeds, const Mat3& C_b_n,
                                       const Vec3& rate_b, const Vec3& accel_n) {
  const LdvFrame f = ldv_frame(ldv, speeds, C_b_n);
  LdvVelocity out;
  out.v_n = imu_velocity(ldv, f, C_b_n, rate_b, accel_n);
  LdvVelocityJacobian& j = out.jacobian;
  j.attitude = skew(out.v_n);
  j.phi_mz = f.C_m_n * f.v_m.cross(Vec3::UnitZ());
  Eigen::Matrix<double, 3, 2> ct = Eigen::Matrix<double, 3, 2>::Zero();
  ct.bottomRows<2>() = c_theta(f.v_yz, ldv.theta_d + ldv.errors.dtheta1, ldv.theta_d + ldv.errors.dtheta2);
  j.dtheta = f.C_m_n * ct;
  j.scale = f.C_m_n * f.v_m;
  j.lever_arm = C_b_n * in_beam_plane_b(ldv) * skew(rate_b);
  j.delay = -body_velocity_rate_n(ldv, f, C_b_n, rate_b, accel_n);
  return out;
}

}  // namespace ldvrig::nav
