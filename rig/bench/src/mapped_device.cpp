#include "ldvrig/rig/bench/mapped_device.hpp"

#include <cmath>
#include <thread>

#include <fmt/format.h>

#include "ldvrig/rig/bench/interrupt.hpp"
#include "ldvrig/rig/registers/register_codec.hpp"

namespace ldvrig::rig {

double MappedDevice::read(const std::string& name) {
  const Quantity& q = map_.quantity(name);
  return decode(q, link_.read(q.address, q.words()).data());
}

void MappedDevice::write(const std::string& name, double value) {
  const Quantity& q = map_.quantity(name);
  if (!q.writable) throw ConfigError(map_.file().string() + ": quantity '" + name + "' is read-only");
  link_.write(q.address, encode(q, value));
}

void MappedDevice::pulse(const std::string& control, const std::string& flag) { pulse_image(control, map_.flag(control, flag).image()); }

void MappedDevice::pulse_image(const std::string& control, std::uint16_t image) {
  const Quantity& q = map_.quantity(control);
  link_.write(q.address, std::vector<std::uint16_t>{image});
  link_.write(q.address, std::vector<std::uint16_t>{0});
}

bool MappedDevice::flag(const std::string& status, unsigned word, const std::string& name) const {
  return map_.flag(status, name).in(word);
}

std::chrono::duration<double> wait_until_steady(const std::function<double()>& sample, double target, double tolerance,
                                                std::chrono::duration<double> window,
                                                std::chrono::duration<double> timeout, const std::string& what,
                                                const std::function<std::string(double)>& show, OnInterrupt on_interrupt) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto inside_since = clock::time_point::max();
  for (;;) {
    if (on_interrupt == OnInterrupt::kAbort) throw_if_interrupted();
    const auto now = clock::now();
    const double value = sample();
    if (std::abs(value - target) <= tolerance) {
      if (inside_since == clock::time_point::max()) inside_since = now;
      if (now - inside_since >= window) return inside_since - start;
    } else {
      inside_since = clock::time_point::max();
    }
    if (now - start > timeout)
      throw std::runtime_error(fmt::format("{} did not settle at {} within {:.1f} s: it reads {}", what, show(target),
                                           timeout.count(), show(value)));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // the polling period of the readback
  }
}

}  // namespace ldvrig::rig
