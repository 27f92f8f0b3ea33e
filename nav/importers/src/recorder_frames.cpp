#include "ldvrig/nav/importers/recorder_frames.hpp"

namespace ldvrig::nav {

Euler euler_from_frd_ned(double roll, double pitch, double yaw) {
  const Mat3 C_frd_ned = rot_z(yaw) * rot_y(pitch) * rot_x(roll);
  // The same permutation takes b into forward-right-down and North-East-Down into ENU.
  Mat3 swap;
  swap << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return euler_from_dcm(swap * C_frd_ned * swap);
}

}  // namespace ldvrig::nav
