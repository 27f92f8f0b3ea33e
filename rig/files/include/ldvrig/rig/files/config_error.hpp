#pragma once
// A configuration file (station, register map, plan, limits, sim-bench) that cannot be used.
#include <stdexcept>

namespace ldvrig::rig {

// The message names the file and the key (or line) of what is wrong.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ldvrig::rig
