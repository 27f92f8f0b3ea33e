#include "simulated_ldv_bench.hpp"

#include <CLI/CLI.hpp>

#include <numbers>

#include "field_checks.hpp"

namespace ldvrig::app {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

fixtures::LdvDut emulated_dut(const SimulatedDut& d) {
  fixtures::LdvDut dut;
  dut.serial = d.serial;
  dut.dtheta1_rad = d.dtheta1_deg * kDeg;
  dut.dtheta2_rad = d.dtheta2_deg * kDeg;
  dut.scale = d.scale;
  dut.latency_s = d.latency_ms * 1e-3;
  dut.noise_seed = d.noise_seed;
  dut.mutant = d.mutant;
  dut.fifo_frames = d.fifo_frames;
  return dut;
}

EmulatedLdvs::EmulatedLdvs(const SimulatedDut& d, const fixtures::EmulatedLdv::PoseSource& pose)
    : dut_(std::make_unique<fixtures::EmulatedLdv>(emulated_dut(d), pose)) {
  if (!d.other_ldv) return;
  fixtures::LdvDut other = emulated_dut(d);
  other.serial = *d.other_ldv;
  other.noise_seed = d.noise_seed + 1;  // another unit
  other.usb_address = 3;
  other_ = std::make_unique<fixtures::EmulatedLdv>(other, pose);
}

SimulatedLdvBench::SimulatedLdvBench(const SimulatedDut& d, const fixtures::SimBenchConfig& bench) : bench_(bench) {
  const double yaw = d.fixture_yaw_deg * kDeg;
  ldvs_ = std::make_unique<EmulatedLdvs>(d, [this, yaw](double) {
    return nav::BenchPose{bench_.belt().surface_speed(), bench_.true_position("tilt"),
                          bench_.true_position("rotation") + yaw};
  });
}

void add_simulated_dut_options(CLI::App* cmd, SimulatedDut& d) {
  cmd->add_option("--sim-dut-dtheta1-deg", d.dtheta1_deg, "--sim: the DUT's true theta_1 - theta_d")->capture_default_str();
  cmd->add_option("--sim-dut-dtheta2-deg", d.dtheta2_deg, "--sim: the DUT's true theta_2 - theta_d")->capture_default_str();
  cmd->add_option("--sim-dut-scale", d.scale, "--sim: the DUT's true scale error")->capture_default_str();
  cmd->add_option("--sim-dut-latency-ms", d.latency_ms, "--sim: the DUT's output latency")->capture_default_str();
  cmd->add_option("--sim-dut-noise-seed", d.noise_seed, "--sim: the seed of the DUT's probe noise (another seed, another unit)")
      ->capture_default_str();
  cmd->add_option("--sim-fixture-yaw-deg", d.fixture_yaw_deg, "--sim: the fixture's yaw zero offset")->capture_default_str();
  cmd->add_option("--sim-dut-serial", d.serial, "--sim: the DUT's serial number (1..16 printable ASCII characters, as the protocol's field)")
      ->capture_default_str()
      ->check(kSerialField);
  cmd->add_option("--sim-other-ldv", d.other_ldv, "--sim: a second emulated LDV on the bus, of this serial (the DUT's truths): a\n"
                                                  "command without --serial must then refuse to choose")
      ->check(kSerialField);
}

}  // namespace ldvrig::app
