#pragma once
// The records of a drive, one per line of its CSV files (docs/drive-format.md).
#include "ldvrig/nav/earth/nav_state.hpp"

namespace ldvrig::nav {

struct LdvSample {
  double t = 0.0;
  double v1 = 0.0;  // m/s, line-of-sight speed of probe 1
  double v2 = 0.0;  // m/s, probe 2
  bool valid = true;
};

// A wheel-speed sensor's (odometer's) speed over the ground along the vehicle, as the car reports it.
struct OdometerSample {
  double t = 0.0;
  double speed_mps = 0.0;
  bool valid = true;  // an invalid sample's speed is not used
};

struct GnssFix {
  double t = 0.0;
  Geodetic pos;
  Vec3 sigma_enu = Vec3::Zero();  // m, 1-sigma east, north, up
};

// A span of the drive without fixes: given to a filter, or found in its GNSS file.
struct GnssOutage {
  double start_s = 0.0;
  double duration_s = 0.0;
};

struct TruthSample {
  double t = 0.0;
  Geodetic pos;
  Vec3 v_n = Vec3::Zero();
  Euler attitude;  // of b
};

}  // namespace ldvrig::nav
