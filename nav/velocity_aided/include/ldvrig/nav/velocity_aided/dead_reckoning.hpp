#pragma once
// Dead reckoning from the three gyros and the 2D LDV, with height and no GNSS (the paper's
// Figs. 7 and 10): the attitude update of the mechanization, the LDV's exact inverse with the
// given parameters rotated by phi_mz into b and by C_b_n into n (less the lever arm's rotation,
// plus the delay's acceleration, where the calibration has them), and the position from the
// velocity through every LDV sample of the epoch (trapezoidal from sample to sample, each rotated
// with the attitude at its time, interpolated over the epoch). While the LDV's samples are
// invalid the last valid velocity in b is held.
#include <filesystem>
#include <span>

#include "ldvrig/nav/drive_files/drive_io.hpp"
#include "ldvrig/nav/inertial/coning_sculling.hpp"
#include "ldvrig/nav/inertial/navigation_run.hpp"
#include "ldvrig/nav/velocity_sensors/ldv_installation.hpp"

namespace ldvrig::nav {

class DeadReckoner {
 public:
  DeadReckoner(const NavState& start, const ConingSculling& history, const LdvInstallation& ldv);
  // One IMU epoch; ldv: the LDV samples since the last epoch, up to this one (none: hold the last
  // valid velocity).
  void update(const ImuSample& s, std::span<const LdvSample> ldv);
  const NavState& state() const { return cur_; }

 private:
  InstalledLdv ldv_;
  NavState cur_, prev_;
  ConingSculling history_;
  Vec3 v_b_ = Vec3::Zero();
  LatitudeTrack lat_track_;
};

struct DrCounters {
  std::size_t ldv_samples = 0;
  std::size_t ldv_invalid = 0;
};

// A navigator that reads ldv.csv alongside the IMU; counters are filled as it runs.
NavigatorFactory dead_reckoning_navigator(const std::filesystem::path& drive_dir, const LdvInstallation& ldv,
                                          DrCounters* counters = nullptr);

}  // namespace ldvrig::nav
