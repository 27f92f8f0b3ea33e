#include "simulated_bench.hpp"

#include <numbers>

namespace ldvrig::app {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
const std::filesystem::path kMaps = LDVRIG_FIXTURE_MAPS_DIR;

rig::DeviceConfig device(const char* name, int port, const char* map) {
  rig::DeviceConfig d;
  d.link.device_name = name;
  d.link.port = port;
  d.map = kMaps / map;
  return d;
}
}  // namespace

SimulatedBench::SimulatedBench()
    : stage_(kMaps / "sim-stage.toml", fixtures::ModbusServer::tcp()), belt_(kMaps / "sim-belt.toml", fixtures::ModbusServer::tcp()) {
  station_.file = "(simulated bench)";
  station_.id = "sim";
  station_.stage = device("sim-stage", stage_.server().port(), "sim-stage.toml");
  station_.belt = device("sim-belt", belt_.server().port(), "sim-belt.toml");
  const std::string source = "the simulated bench's limits";
  station_.tilt = {-20 * kDeg, 20 * kDeg, 30 * kDeg, 100 * kDeg, source};
  station_.rotation = {-45 * kDeg, 45 * kDeg, 30 * kDeg, 100 * kDeg, source};
  station_.belt_limits = {3.0, source};
}

}  // namespace ldvrig::app
