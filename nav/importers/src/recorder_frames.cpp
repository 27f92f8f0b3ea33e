#include "ldvrig/nav/importers/recorder_frames.hpp"

#include <cmath>
#include <numbers>

namespace ldvrig::nav {

Euler euler_from_frd_ned(double roll, double pitch, double yaw) {
  const Mat3 C_frd_ned = rot_z(yaw) * rot_y(pitch) * rot_x(roll);
  // The same permutation takes b into forward-right-down and North-East-Down into ENU.
  Mat3 swap;
  swap << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return euler_from_dcm(swap * C_frd_ned * swap);
}

Euler euler_from_span(double roll, double pitch, double azimuth) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double yaw = std::remainder(-azimuth, kTwoPi);
  if (yaw <= -std::numbers::pi) yaw += kTwoPi;
  return {pitch, roll, yaw};
}

}  // namespace ldvrig::nav
