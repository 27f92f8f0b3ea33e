#pragma once
// The LDV as installed on the vehicle: its error parameters, where it sits relative to the IMU
// and how late its output is. Turns one LDV sample into the IMU's velocity in n, and gives the
// Jacobian of that velocity's error with respect to every LDV parameter (the rows of eq. 10
// and of the optional states). Dead reckoning and the calibration filter share it.
#include <optional>

#include "ldvrig/nav/velocity_sensors/ldv_model.hpp"

namespace ldvrig::nav {

struct LdvInstallation {
  LdvErrors errors;
  Vec3 lever_arm_b = Vec3::Zero();  // m, LDV relative to the IMU, in b
  double delay_s = 0.0;             // the LDV reports the velocity of delay_s ago
  double theta_d = kDesignInclinationRad;
  // The vehicle's no-slip point (the rear axle's middle) relative to the IMU, in b: there the
  // lateral velocity is zero, so the IMU's is -(w x no_slip_point) across the LDV's beam plane.
  Vec3 no_slip_point_b = Vec3::Zero();
};

// Jacobian of (computed - true) IMU velocity in n with respect to the truth minus the assumed
// value of each parameter, and to the INS attitude error phi.
struct LdvVelocityJacobian {
  Mat3 attitude;                           // (V_n x)
  Vec3 phi_mz;
  Eigen::Matrix<double, 3, 2> dtheta;
  Vec3 scale;
  Mat3 lever_arm;
  Vec3 delay;
};

struct LdvVelocity {
  Vec3 v_n;
  LdvVelocityJacobian jacobian;
};

// An installation with its constant terms worked out once (the model's sines and cosines, C_m_b,
// the beam plane in b): dead reckoning holds one for the whole drive.
class InstalledLdv {
 public:
  explicit InstalledLdv(const LdvInstallation& ldv);

  // The IMU's velocity in n from one LDV sample (the beams' Y_m-Z_m part, and across it what the
  // no-slip point makes of the rotation);
  // rate_b: angular rate of b (gyro), accel_n: acceleration in n (for the delay).
  Vec3 velocity_n(const ProbeSpeeds& speeds, const Mat3& C_b_n, const Vec3& rate_b, const Vec3& accel_n) const;
  // The same in b, with the acceleration in b (specific force plus gravity): dead reckoning's,
  // which needs no rotation into n and back.
  Vec3 velocity_b(const ProbeSpeeds& speeds, const Vec3& rate_b, const Vec3& accel_b) const;
  // The same with its Jacobian, for the filter.
  LdvVelocity velocity_with_jacobian(const ProbeSpeeds& speeds, const Mat3& C_b_n, const Vec3& rate_b,
                                     const Vec3& accel_n) const;

 private:
  struct Frame;  // the LDV's own velocity in m, for one sample
  Frame frame(const ProbeSpeeds& speeds) const;
  Vec3 body_velocity_rate_b(const Vec3& v_b, const Vec3& rate_b, const Vec3& accel_b) const;
  Vec3 imu_velocity_b(const Vec3& v_b, const Vec3& rate_b, const Vec3& accel_b) const;

  LdvInstallation ldv_;
  LdvModel model_;
  Mat3 C_m_b_;
  Mat3 beam_plane_b_;  // projects b-frame vectors onto the Y_m-Z_m plane that the beams see
  Mat3 lateral_b_;     // and onto X_m, across it
};

}  // namespace ldvrig::nav
