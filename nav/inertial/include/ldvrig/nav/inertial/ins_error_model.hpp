#pragma once
// The INS error dynamics in ENU for the horizontal filter of the paper (eq. 11), psi-angle form
// with C_b_n(computed) = (I - phi x) C_b_n(true), position errors in metres east and north
// (dL = dN / (R_M + h), dlambda = dE / ((R_N + h) cos L)), the vertical channel outside:
//
//   phi'   = -w_in x phi + dw_in(dv, dp) - C_b_n eps
//   dv_EN' = [f_n x phi + C_b_n[:, xy] nabla - (2 w_ie + w_en) x dv - (2 dw_ie + dw_en) x v]_EN
//   dp_EN' = dv_EN
//   eps' = w_eps, nabla' = w_nabla (the bias instability's driving noise, imu_spec.hpp); gyro and
//   accelerometer white noise drive phi and dv.
#include "ldvrig/nav/earth/nav_state.hpp"
#include "ldvrig/nav/inertial/imu_spec.hpp"

namespace ldvrig::nav {

// Indices of the 12 INS error states; LDV states follow from index 12.
namespace ins_state {
inline constexpr int kAttitude = 0;   // phi_E, phi_N, phi_U
inline constexpr int kVelocity = 3;   // dv_E, dv_N
inline constexpr int kPosition = 5;   // dp_E, dp_N (m)
inline constexpr int kGyroBias = 7;   // eps_x, eps_y, eps_z (b)
inline constexpr int kAccelBias = 10; // nabla_x, nabla_y (b)
inline constexpr int kCount = 12;
}  // namespace ins_state

using Mat12 = Eigen::Matrix<double, 12, 12>;

// F of the 12 INS error states at a state and specific force in n.
Mat12 ins_error_dynamics(const NavState& s, const Vec3& specific_force_n);

// Discrete process noise of the 12 INS error states over dt: angle and velocity random walk, and
// the bias instability's driving noise.
Mat12 ins_process_noise(const ImuSpec& spec, double dt);

}  // namespace ldvrig::nav
