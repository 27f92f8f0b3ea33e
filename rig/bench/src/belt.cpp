#include "ldvrig/rig/bench/belt.hpp"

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
  const RegisterMap& m = device_.map();
  if (m.has_flag("control", "forward")) {
    device_.write("speed_command", std::abs(speed));
    device_.pulse_image("control", static_cast<std::uint16_t>(m.flag("control", "run").image() |
                                                              m.flag("control", speed < 0.0 ? "reverse" : "forward").image()));
  } else {
    device_.write("speed_command", speed);
    device_.pulse("control", "run");
  }
}

void Belt::stop() { device_.pulse("control", "stop"); }

void Belt::reset_fault() { device_.pulse("control", "reset_fault"); }

double Belt::signed_speed(double encoder, unsigned status_word) const {
  return device_.map().has_flag("status", "reverse") && device_.flag("status", status_word, "reverse") ? -encoder : encoder;
}

double Belt::encoder() {
  const double v = device_.read("speed_encoder");
  if (!device_.map().has_flag("status", "reverse")) return v;
  return signed_speed(v, static_cast<unsigned>(device_.read("status")));
}

BeltStatus Belt::status() {
  const RegisterMap& m = device_.map();
  BeltStatus s;
  const std::vector<double> v = device_.read_snapshot({"status", "speed_encoder", "fault_code"});
  const auto word = static_cast<unsigned>(v[0]);
  s.speed_mps = signed_speed(v[1], word);
  s.running = device_.flag("status", word, "running");
  if (m.has_flag("status", "at_speed")) s.at_speed = device_.flag("status", word, "at_speed");
  s.fault_code = static_cast<int>(v[2]);
  s.fault = m.has_flag("status", "fault") ? device_.flag("status", word, "fault") : s.fault_code != 0;
  s.fault_text = m.fault_text("fault_code", s.fault_code);
  return s;
}

double Belt::encoder_unless_faulted() {
  const BeltStatus s = status();
  if (s.fault)
    throw DeviceFault(fmt::format("{}: belt drive fault ({}) at {:.4f} m/s", device_.describe(), s.fault_text, s.speed_mps));
  return s.speed_mps;
}

std::chrono::duration<double> Belt::wait_at_speed(double speed, double tolerance, std::chrono::duration<double> window,
                                                  std::chrono::duration<double> timeout) {
  return wait_until_steady([&] { return encoder_unless_faulted(); }, speed, tolerance, window, timeout, "belt",
                           [](double v) { return fmt::format("{:.4f} m/s", v); }, OnInterrupt::kAbort, poll_period_);
}

}  // namespace ldvrig::rig
