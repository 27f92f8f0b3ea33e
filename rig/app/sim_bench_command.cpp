// ldvrig sim-bench: the simulated stage and belt as standalone Modbus servers, for a user's own
// tools and CI; runs until SIGINT or SIGTERM.
#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "commands.hpp"
#include "ldvrig/rig/interrupt.hpp"
#include "simulated_bench.hpp"

namespace ldvrig::app {

namespace {

void write_station(const rig::StationConfig& s, const std::filesystem::path& file) {
  std::ofstream out(file);
  out << "# Station of a running `ldvrig sim-bench`.\n[station]\nid = \"sim-bench\"\n";
  for (const auto& [name, d] : {std::pair{"stage", s.stage}, std::pair{"belt", s.belt}})
    out << fmt::format("[{}]\ntransport = \"tcp\"\nhost = \"{}\"\nport = {}\nunit_id = {}\nmap = \"{}\"\n", name, d.link.host,
                       d.link.port, d.link.unit_id, std::filesystem::absolute(d.map).string());
  out << "[limits]\ntilt_deg = [-20, 20]\nrotation_deg = [-45, 45]\naxis_max_speed_deg_s = 30\n"
         "axis_max_acceleration_deg_s2 = 100\nbelt_max_speed_mps = 3\n";
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

}  // namespace

void add_sim_bench_command(CLI::App& app, const GlobalOptions&) {
  auto station = std::make_shared<std::optional<std::filesystem::path>>();
  CLI::App* cmd = app.add_subcommand(
      "sim-bench",
      "Serve the simulated stage and belt as Modbus TCP servers on loopback (maps in fixtures/maps/) until\n"
      "SIGINT or SIGTERM; prints their addresses, and with --write-station a station file for --station.");
  cmd->add_option("--write-station", *station, "Write a station configuration pointing at the servers");
  cmd->callback([station] {
    SimulatedBench bench;
    const rig::StationConfig& s = bench.station();
    fmt::print("stage: tcp 127.0.0.1:{} unit {} map {}\n", s.stage.link.port, s.stage.link.unit_id, s.stage.map.string());
    fmt::print("belt:  tcp 127.0.0.1:{} unit {} map {}\n", s.belt.link.port, s.belt.link.unit_id, s.belt.map.string());
    if (*station) {
      write_station(s, **station);
      fmt::print("station: {}\n", station->value().string());
    }
    std::fflush(stdout);
    while (rig::interrupt_signal() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));  // until a signal
    fmt::print("sim-bench: stopped by signal {}\n", rig::interrupt_signal());
  });
}

}  // namespace ldvrig::app
