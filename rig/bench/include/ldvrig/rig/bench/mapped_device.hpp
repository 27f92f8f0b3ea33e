#pragma once
// A Modbus device seen through its register map: quantities read and written in SI units, command
// flags pulsed, status flags tested; and the bounded wait until a readback holds steady at a value.
// The stage and belt drivers are built on it.
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "ldvrig/rig/bench/modbus_link.hpp"
#include "ldvrig/rig/registers/register_map.hpp"

namespace ldvrig::rig {

// A device reported a fault (its fault flag or code); the message names the device and the code.
class DeviceFault : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class MappedDevice {
 public:
  MappedDevice(ModbusLink& link, const RegisterMap& map) : link_(link), map_(map) {}

  double read(const std::string& quantity);
  // Several quantities as one sample: every run of them that the map lays side by side with no gap
  // (an axis's status, fault code and velocity) in one request, so that a status word and its fault
  // code belong to one moment and one reply. The values come in the order of the names.
  std::vector<double> read_snapshot(const std::vector<std::string>& quantities);
  void write(const std::string& quantity, double value);  // throws ConfigError if read-only
  // Writes a command flag's image to a control register, then clears it (devices act on the
  // edge); pulse_image writes several flags at once (a VFD's run with its direction).
  void pulse(const std::string& control, const std::string& flag);
  void pulse_image(const std::string& control, std::uint16_t image);
  bool flag(const std::string& status, unsigned word, const std::string& flag) const;
  const RegisterMap& map() const { return map_; }
  std::string describe() const { return link_.describe(); }

 private:
  void send(int address, const std::vector<std::uint16_t>& words);  // by the map's write function

  ModbusLink& link_;
  const RegisterMap& map_;
};

// Polls sample() every poll_period until it stays within tolerance of target for window; returns
// how long it took to get there, or throws std::runtime_error "<what> did not settle at ...: it
// reads ...", or Aborted when SIGINT or SIGTERM asked to stop (unless the wait is part of stopping).
// The period paces the requests a wait sends (real drives' Modbus stacks are slow): 20 ms unless
// the station's [waits] poll_period_s says otherwise.
enum class OnInterrupt { kAbort, kCarryOn };
inline constexpr std::chrono::duration<double> kDefaultPollPeriod{0.02};
std::chrono::duration<double> wait_until_steady(const std::function<double()>& sample, double target, double tolerance,
                                                std::chrono::duration<double> window,
                                                std::chrono::duration<double> timeout, const std::string& what,
                                                const std::function<std::string(double)>& show,
                                                OnInterrupt on_interrupt = OnInterrupt::kAbort,
                                                std::chrono::duration<double> poll_period = kDefaultPollPeriod);

}  // namespace ldvrig::rig
