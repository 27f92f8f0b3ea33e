#include "ldvrig/rig/stage.hpp"

#include <cmath>
#include <numbers>
#include <thread>

#include <fmt/format.h>

#include "ldvrig/rig/register_codec.hpp"

namespace ldvrig::rig {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

void check(double value, double lo, double hi, const std::string& what, const std::string& unit, double to_unit,
           const std::string& source) {
  if (!(value >= lo && value <= hi))
    throw LimitError(fmt::format("{} {:.4f} {} is outside the soft limits [{:.4f}, {:.4f}] {} ({}); nothing was sent", what,
                                 value / to_unit, unit, lo / to_unit, hi / to_unit, unit, source));
}
}  // namespace

const char* axis_name(StageAxis a) { return a == StageAxis::kTilt ? "tilt" : "rotation"; }

Stage::Stage(ModbusLink& link, const RegisterMap& map, AxisLimits tilt, AxisLimits rotation)
    : link_(link), map_(map), tilt_(std::move(tilt)), rotation_(std::move(rotation)) {}

double Stage::read(const std::string& name) {
  const Quantity& q = map_.quantity(name);
  return decode(q, link_.read(q.address, q.words()).data());
}

void Stage::write(const std::string& name, double value) {
  const Quantity& q = map_.quantity(name);
  if (!q.writable) throw MapError(map_.file().string() + ": quantity '" + name + "' is read-only");
  link_.write(q.address, encode(q, value));
}

void Stage::pulse(StageAxis a, const char* bit) {
  const std::string control = std::string(axis_name(a)) + "_control";
  const Quantity& q = map_.quantity(control);
  const std::uint16_t word = static_cast<std::uint16_t>(1U << map_.bit(control, bit));
  link_.write(q.address, std::vector<std::uint16_t>{word});
  link_.write(q.address, std::vector<std::uint16_t>{0});
}

AxisStatus Stage::status(StageAxis a) {
  const std::string n = axis_name(a);
  AxisStatus s;
  s.position_rad = read(n + "_position");
  s.velocity_rad_s = read(n + "_velocity");
  const auto word = static_cast<unsigned>(read(n + "_status"));
  const auto bit = [&](const char* b) { return ((word >> map_.bit(n + "_status", b)) & 1U) != 0; };
  s.enabled = bit("enabled");
  s.homed = bit("homed");
  s.moving = bit("moving");
  s.in_position = bit("in_position");
  s.fault = bit("fault");
  s.fault_code = static_cast<int>(read(n + "_fault_code"));
  return s;
}

void Stage::enable(StageAxis a) { pulse(a, "enable"); }
void Stage::home(StageAxis a) { pulse(a, "home"); }
void Stage::stop(StageAxis a) { pulse(a, "stop"); }

void Stage::move_to(StageAxis a, double position, double speed, double accel) {
  const AxisLimits& l = limits(a);
  const std::string n = axis_name(a);
  check(position, l.min_rad, l.max_rad, n + " target", "deg", kDeg, l.source);
  check(speed, 0.0, l.max_speed_rad_s, n + " speed", "deg/s", kDeg, l.source);
  check(accel, 0.0, l.max_accel_rad_s2, n + " acceleration", "deg/s^2", kDeg, l.source);
  write(n + "_target", position);
  write(n + "_speed", speed);
  write(n + "_acceleration", accel);
  pulse(a, "start_move");
}

std::chrono::duration<double> Stage::wait_settled(StageAxis a, double target, double tolerance,
                                                  std::chrono::duration<double> window,
                                                  std::chrono::duration<double> timeout) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto inside_since = clock::time_point::max();
  double last = 0.0;
  for (;;) {
    const auto now = clock::now();
    last = status(a).position_rad;
    if (std::abs(last - target) <= tolerance) {
      if (inside_since == clock::time_point::max()) inside_since = now;
      if (now - inside_since >= window) return inside_since - start;
    } else {
      inside_since = clock::time_point::max();
    }
    if (now - start > timeout)
      throw std::runtime_error(fmt::format("{} did not settle at {:.4f} deg within {:.1f} s: the encoder reads {:.4f} deg",
                                           axis_name(a), target / kDeg, timeout.count(), last / kDeg));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // the polling period of the readback
  }
}

}  // namespace ldvrig::rig
