#pragma once
// A wheel-speed sensor (odometer) as installed: it reports the vehicle's speed along its own
// forward axis at the rear axle's middle (the no-slip point r), where the vehicle moves neither
// sideways nor up (the non-holonomic constraints), scaled by its error. The vehicle's frame v is
// the IMU's b turned by the installation's heading misalignment (about z) and pitch misalignment
// (about x): C_v_b = Rz(heading) Rx(pitch). So one speed s gives the IMU's whole velocity:
//   v_b = s / (1 + scale) * C_v_b y  -  w x r.
// The Jacobian of that velocity's error (computed - true) with respect to the truth minus the
// assumed value of each parameter is what a filter that calibrates the odometer needs (the
// classic odometer calibration: scale, pitch and heading misalignment from the DGPS).
#include "ldvrig/nav/earth/rotation.hpp"

namespace ldvrig::nav {

struct OdometerErrors {
  double scale = 0.0;    // the reported speed is (1 + scale) times the true one
  double pitch = 0.0;    // rad, the vehicle's forward axis above b's x-y plane
  double heading = 0.0;  // rad, the vehicle's forward axis turned counter-clockwise from b's y
};

struct OdometerInstallation {
  OdometerErrors errors;
  Vec3 no_slip_point_b = Vec3::Zero();  // the rear axle's middle from the IMU, in b
};

struct OdometerVelocityJacobian {
  Mat3 attitude;  // (v_n x), as for the LDV
  Vec3 scale, pitch, heading;
};

struct OdometerVelocity {
  Vec3 v_n;
  OdometerVelocityJacobian jacobian;
};

class InstalledOdometer {
 public:
  explicit InstalledOdometer(const OdometerInstallation& odometer);

  // The IMU's velocity in b from one speed; rate_b: the angular rate of b over the ground.
  Vec3 velocity_b(double speed_mps, const Vec3& rate_b) const;
  // In n, with its Jacobian, for a filter.
  OdometerVelocity velocity_with_jacobian(double speed_mps, const Mat3& C_b_n, const Vec3& rate_b) const;
  // What the odometer reports for the IMU's true velocity in b (the simulator's side).
  double speed_of(const Vec3& v_b, const Vec3& rate_b) const;

 private:
  OdometerInstallation odometer_;
  Vec3 forward_b_;  // the vehicle's forward axis in b
};

}  // namespace ldvrig::nav
