#pragma once
// The in-process simulated bench of --sim runs: the simulated stage and belt as real Modbus TCP
// servers on loopback, and a station configuration that points at them. Only the ldvrig
// program wires fixtures in; the rig library never does.
#include <memory>

#include "ldvrig/fixtures/sim_belt.hpp"
#include "ldvrig/fixtures/sim_stage.hpp"
#include "ldvrig/rig/station_config.hpp"

namespace ldvrig::app {

class SimulatedBench {
 public:
  SimulatedBench();
  const rig::StationConfig& station() const { return station_; }
  fixtures::SimStage& stage() { return stage_; }
  fixtures::SimBelt& belt() { return belt_; }

 private:
  fixtures::SimStage stage_;
  fixtures::SimBelt belt_;
  rig::StationConfig station_;
};

}  // namespace ldvrig::app
