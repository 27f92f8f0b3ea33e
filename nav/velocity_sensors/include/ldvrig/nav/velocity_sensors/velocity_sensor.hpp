#pragma once
// The vehicle's velocity sensors that the navigation knows: the 2D LDV (ldv.csv) and a wheel-speed
// sensor, the odometer (odo.csv). Named as the command line and calib.json's `sensor` name them.
#include <optional>
#include <string_view>

namespace ldvrig::nav {

enum class VelocitySensor { ldv, odometer };

constexpr std::string_view sensor_name(VelocitySensor s) { return s == VelocitySensor::ldv ? "ldv" : "odometer"; }
constexpr std::optional<VelocitySensor> sensor_named(std::string_view name) {
  if (name == "ldv") return VelocitySensor::ldv;
  if (name == "odometer") return VelocitySensor::odometer;
  return std::nullopt;
}

}  // namespace ldvrig::nav
