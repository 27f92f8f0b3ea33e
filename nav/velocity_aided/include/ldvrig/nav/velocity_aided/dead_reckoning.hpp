#pragma once
// Dead reckoning from the three gyros and a velocity sensor, with height and no GNSS (the paper's
// Figs. 7 and 10): the attitude update of the mechanization, the IMU's velocity in b from each
// sample of the sensor with the given parameters (the 2D LDV's exact inverse, rotated by phi_mz
// into b, less the lever arm's rotation, plus the delay's acceleration, where the calibration has
// them; or an odometer's speed along the vehicle with the non-holonomic constraints), rotated by
// C_b_n into n, and the position from the velocity through every sample of the epoch
// (trapezoidal from sample to sample, each rotated with the attitude at its time, interpolated
// over the epoch). While the sensor's samples are invalid the last valid velocity in b is held.
#include <filesystem>
#include <span>

#include "ldvrig/nav/drive_files/drive_io.hpp"
#include "ldvrig/nav/inertial/coning_sculling.hpp"
#include "ldvrig/nav/inertial/navigation_run.hpp"
#include "ldvrig/nav/velocity_sensors/ldv_installation.hpp"
#include "ldvrig/nav/velocity_sensors/odometer_model.hpp"

namespace ldvrig::nav {

// What dead reckoning needs of a sensor: its record, its model as installed, and the IMU's
// velocity in b from one sample (accel_b: the specific force less gravity, for the LDV's delay).
struct LdvDeadReckoningSensor {
  using Sample = LdvSample;
  using Installed = InstalledLdv;
  static Vec3 velocity_b(const Installed& m, const Sample& x, const Vec3& rate_b, const Vec3& accel_b) {
    return m.velocity_b({x.v1, x.v2}, rate_b, accel_b);
  }
};
struct OdometerDeadReckoningSensor {
  using Sample = OdometerSample;
  using Installed = InstalledOdometer;
  static Vec3 velocity_b(const Installed& m, const Sample& x, const Vec3& rate_b, const Vec3&) {
    return m.velocity_b(x.speed_mps, rate_b);
  }
};

template <class Sensor>
class DeadReckoner {
 public:
  DeadReckoner(const NavState& start, const ConingSculling& history, const typename Sensor::Installed& sensor);
  // One IMU epoch; samples: the sensor's since the last epoch, up to this one (none: hold the last
  // valid velocity).
  void update(const ImuSample& s, std::span<const typename Sensor::Sample> samples);
  const NavState& state() const { return cur_; }

 private:
  typename Sensor::Installed sensor_;
  NavState cur_, prev_;
  ConingSculling history_;
  Vec3 v_b_ = Vec3::Zero();
  LatitudeTrack lat_track_;
};

struct DrCounters {
  std::size_t samples = 0;  // the sensor's, after the alignment
  std::size_t invalid = 0;
};

// Navigators that read ldv.csv, or odo.csv, alongside the IMU; counters are filled as they run.
NavigatorFactory dead_reckoning_navigator(const std::filesystem::path& drive_dir, const LdvInstallation& ldv,
                                          DrCounters* counters = nullptr);
NavigatorFactory odometer_dead_reckoning_navigator(const std::filesystem::path& drive_dir, const OdometerInstallation& odometer,
                                                   DrCounters* counters = nullptr);

}  // namespace ldvrig::nav
