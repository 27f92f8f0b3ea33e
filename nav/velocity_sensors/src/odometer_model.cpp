#include "ldvrig/nav/velocity_sensors/odometer_model.hpp"

#include <cmath>

namespace ldvrig::nav {

namespace {
// C_v_b y for the misalignments: (-sin h cos p, cos h cos p, sin p).
Vec3 forward_axis_b(double pitch, double heading) {
  return {-std::sin(heading) * std::cos(pitch), std::cos(heading) * std::cos(pitch), std::sin(pitch)};
}
}  // namespace

InstalledOdometer::InstalledOdometer(const OdometerInstallation& odometer)
    : odometer_(odometer), forward_b_(forward_axis_b(odometer.errors.pitch, odometer.errors.heading)) {}

Vec3 InstalledOdometer::velocity_b(double speed_mps, const Vec3& rate_b) const {
  return speed_mps / (1.0 + odometer_.errors.scale) * forward_b_ - rate_b.cross(odometer_.no_slip_point_b);
}

double InstalledOdometer::speed_of(const Vec3& v_b, const Vec3& rate_b) const {
  return (1.0 + odometer_.errors.scale) * forward_b_.dot(v_b + rate_b.cross(odometer_.no_slip_point_b));
}

OdometerVelocity InstalledOdometer::velocity_with_jacobian(double speed_mps, const Mat3& C_b_n, const Vec3& rate_b) const {
  const OdometerErrors& e = odometer_.errors;
  const double ground = speed_mps / (1.0 + e.scale);  // the speed over the ground the model assumes
  OdometerVelocity out;
  out.v_n = C_b_n * velocity_b(speed_mps, rate_b);
  out.jacobian.attitude = skew(out.v_n);
  // The truth's parameter minus the assumed: the computed velocity errs by minus each derivative.
  // A scale truly larger than assumed means the assumed divides too little: computed too fast.
  out.jacobian.scale = C_b_n * (ground / (1.0 + e.scale) * forward_b_);
  const Vec3 d_pitch(std::sin(e.heading) * std::sin(e.pitch), -std::cos(e.heading) * std::sin(e.pitch), std::cos(e.pitch));
  const Vec3 d_heading(-std::cos(e.heading) * std::cos(e.pitch), -std::sin(e.heading) * std::cos(e.pitch), 0.0);
  out.jacobian.pitch = -C_b_n * (ground * d_pitch);
  out.jacobian.heading = -C_b_n * (ground * d_heading);
  return out;
}

}  // namespace ldvrig::nav
