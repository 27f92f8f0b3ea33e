#pragma once
// The belt over Modbus, through its register map: signed speed in m/s, run, stop, status,
// encoder speed, and waiting until the speed has settled. The soft limit on speed is checked
// before anything is sent.
#include <chrono>
#include <string>

#include "ldvrig/rig/mapped_device.hpp"
#include "ldvrig/rig/stage.hpp"

namespace ldvrig::rig {

struct BeltLimits {
  double max_speed_mps = 5.0;
  std::string source = "default limits";
};

// Throws LimitError if a speed is beyond the soft limit; needs no device, sends nothing.
void check_belt_speed(const BeltLimits& limits, double speed_mps);

struct BeltStatus {
  double speed_mps = 0.0;  // encoder
  bool running = false, at_speed = false, fault = false;
  int fault_code = 0;
};

class Belt {
 public:
  Belt(ModbusLink& link, const RegisterMap& map, BeltLimits limits);

  // Throws LimitError (before sending anything) above the soft limit.
  void run(double speed_mps);
  void stop();
  BeltStatus status();
  double encoder();  // the encoder speed alone, one request
  // Waits until the encoder speed stays within tolerance of speed for window; returns how long
  // that took, or throws naming the speed it reads and the timeout.
  std::chrono::duration<double> wait_at_speed(double speed_mps, double tolerance_mps, std::chrono::duration<double> window,
                                              std::chrono::duration<double> timeout);

 private:
  MappedDevice device_;
  BeltLimits limits_;
};

}  // namespace ldvrig::rig
