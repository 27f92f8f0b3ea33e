#pragma once
// Values in SI units to and from the register images of a map's quantities. 32-bit values are
// packed here, in either word order (libmodbus 3.1.6's modbus_set_float_* write wrong images:
// upstream issues 611 and 665).
#include <cstdint>
#include <vector>

#include "ldvrig/rig/registers/register_map.hpp"

namespace ldvrig::rig {

// Rounds to the nearest count; throws ConfigError naming the quantity if the value does not fit.
std::vector<std::uint16_t> encode(const Quantity& q, double value);
double decode(const Quantity& q, const std::uint16_t* words);

}  // namespace ldvrig::rig
