#include "ldvrig/rig/belt.hpp"

#include <cmath>

#include <fmt/format.h>

namespace ldvrig::rig {

Belt::Belt(ModbusLink& link, const RegisterMap& map, BeltLimits limits) : device_(link, map), limits_(std::move(limits)) {}

void check_belt_speed(const BeltLimits& limits, double speed) {
  if (!(std::abs(speed) <= limits.max_speed_mps))
    throw LimitError(fmt::format("belt speed {:.3f} m/s is outside the soft limit of +-{:.3f} m/s ({}); nothing was sent",
                                 speed, limits.max_speed_mps, limits.source));
}

void Belt::run(double speed) {
  check_belt_speed(limits_, speed);
  device_.write("speed_command", speed);
  device_.pulse("control", "run");
}

void Belt::stop() { device_.pulse("control", "stop"); }

double Belt::encoder() { return device_.read("speed_encoder"); }

BeltStatus Belt::status() {
  BeltStatus s;
  s.speed_mps = device_.read("speed_encoder");
  const auto word = static_cast<unsigned>(device_.read("status"));
  s.running = device_.bit("status", word, "running");
  s.at_speed = device_.bit("status", word, "at_speed");
  s.fault = device_.bit("status", word, "fault");
  s.fault_code = static_cast<int>(device_.read("fault_code"));
  return s;
}

std::chrono::duration<double> Belt::wait_at_speed(double speed, double tolerance, std::chrono::duration<double> window,
                                                  std::chrono::duration<double> timeout) {
  return wait_until_steady([&] { return encoder(); }, speed, tolerance, window, timeout, "belt",
                           [](double v) { return fmt::format("{:.4f} m/s", v); });
}

}  // namespace ldvrig::rig
