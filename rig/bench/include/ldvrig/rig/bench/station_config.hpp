#pragma once
// The station configuration (TOML): the stage's and the belt's links and register maps, and the
// soft limits. Validated on load; every error names the file and the key.
#include <filesystem>
#include <string>

#include "ldvrig/rig/bench/belt.hpp"
#include "ldvrig/rig/bench/modbus_link.hpp"
#include "ldvrig/rig/bench/stage.hpp"

namespace ldvrig::rig {

struct DeviceConfig {
  LinkConfig link;
  std::filesystem::path map;
  double watchdog_s = 1.0;  // the device's communication watchdog, where its map has one; 0 leaves it off
};

struct StationConfig {
  std::filesystem::path file;
  std::string id;
  DeviceConfig stage, belt;
  AxisLimits tilt, rotation;
  BeltLimits belt_limits;
  std::filesystem::path lock_dir;  // [station] lock_dir, for BenchLock; empty: default_lock_dir()

  static StationConfig load(const std::filesystem::path& file);
};

}  // namespace ldvrig::rig
