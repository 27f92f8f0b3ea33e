#pragma once
// The whole simulated bench of `ldvrig fat --sim` and `ldvrig checkout --sim`: the simulated stage
// and belt over Modbus TCP on loopback, and an emulated LDV (umockdev) whose frames come from their
// truth (the belt's surface speed, the stage's true angles, the fixture's yaw zero offset) and the
// DUT's true parameters. The host reaches them through the same drivers as real hardware.
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "ldvrig/fixtures/emulated_ldv.hpp"
#include "simulated_bench.hpp"

namespace ldvrig::app {

struct SimulatedDut {
  double dtheta1_deg = 0.35, dtheta2_deg = -0.22, scale = 0.0015;
  double fixture_yaw_deg = 0.25;  // the rotation encoder's zero against the belt
  double latency_ms = 2.0;
  std::string serial = "LDV-SIM-0001";
  std::uint64_t noise_seed = 7;
  std::optional<std::string> other_ldv;  // --sim-other-ldv: the serial of a second LDV on the bus
  std::optional<std::string> mutant;     // ldv conformance --sim-mutant: a DUT that breaks one rule of PROTOCOL.md
  std::uint32_t fifo_frames = 1U << 17;  // the emulated LDV's buffer (4 MiB)
};

// A DUT without errors, fixture yaw or latency: what the `ldv` commands' --sim shows unless told.
inline SimulatedDut perfect_dut() {
  SimulatedDut d;
  d.dtheta1_deg = d.dtheta2_deg = d.scale = 0.0;
  d.fixture_yaw_deg = d.latency_ms = 0.0;
  return d;
}

// The emulated LDVs of --sim: the DUT, and beside it another unit where --sim-other-ldv asks (the
// same truths, its own serial and USB address), so that a bus of two LDVs can be tried.
class EmulatedLdvs {
 public:
  EmulatedLdvs(const SimulatedDut& dut, const fixtures::EmulatedLdv::PoseSource& pose);
  fixtures::EmulatedLdv& dut() { return *dut_; }

 private:
  std::unique_ptr<fixtures::EmulatedLdv> dut_, other_;
};

class SimulatedLdvBench {
 public:
  SimulatedLdvBench(const SimulatedDut& dut, const fixtures::SimBenchConfig& bench);
  const rig::StationConfig& station() const { return bench_.station(); }
  SimulatedBench& bench() { return bench_; }

 private:
  SimulatedBench bench_;
  std::unique_ptr<EmulatedLdvs> ldvs_;
};

// The emulator's DUT of those truths.
fixtures::LdvDut emulated_dut(const SimulatedDut& dut);

// Adds the --sim-dut-* options of the simulated DUT, and --sim-other-ldv, to a command.
void add_simulated_dut_options(CLI::App* cmd, SimulatedDut& dut);

}  // namespace ldvrig::app
