// ldvrig station check: commissioning a bench without moving it. Every device's unit is read
// quantity by quantity, the station file is held against its maps, and the LDV is identified; a
// table with a verdict per check, exit 0 when the station is usable, 2 naming what is not.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fmt/ranges.h>

#include "bench_args.hpp"
#include "commands.hpp"
#include "field_checks.hpp"
#include "junit_output.hpp"
#include "simulated_ldv_bench.hpp"
#include "station_findings.hpp"

namespace ldvrig::app {

namespace {

using Verdict = rig::StationFinding::Verdict;

struct CheckArgs : BenchArgs {
  bool no_ldv = false;
  std::optional<std::string> ldv_serial;
  std::optional<std::filesystem::path> sim_config;
  std::optional<std::filesystem::path> junit;
};

// Checks, prints the table (or JSON) and, with --junit, the JUnit file; station_id once the station is known.
void check_the_station(const CheckArgs& a, std::string& station_id) {
  const auto began = std::chrono::steady_clock::now();
  if (!a.sim && !a.station) throw std::invalid_argument("say which bench: --station FILE or --sim");
  std::unique_ptr<SimulatedLdvBench> sim;
  if (a.sim)
    sim = std::make_unique<SimulatedLdvBench>(
        SimulatedDut{}, a.sim_config ? fixtures::SimBenchConfig::load(*a.sim_config) : fixtures::SimBenchConfig::defaults());
  const rig::StationConfig config = sim ? sim->station() : rig::StationConfig::load(*a.station);
  station_id = config.id;
  const std::vector<rig::StationFinding> findings = station_findings(config, !a.no_ldv, a.ldv_serial);
  std::vector<std::string> failed;
  for (const auto& f : findings)
    if (f.verdict == Verdict::kFail) failed.push_back(f.device + " " + f.check);
  if (a.json) {
    fmt::print("{}\n", findings_json(config, findings).dump(2));
  } else {
    fmt::print("station {} ({})\n", config.id, config.file.string());
    std::size_t width = 6;  // the longest device name: "rotation" on a station of a drive per axis
    for (const auto& f : findings) width = std::max(width, f.device.size());
    for (const auto& f : findings)
      fmt::print("  {:<{}} {:<12} {:<5} {}\n", f.device, width, f.check, to_string(f.verdict), f.detail);
    fmt::print("{}\n", failed.empty() ? "verdict: the station is usable" : fmt::format("verdict: NOT usable: {}", fmt::join(failed, ", ")));
  }
  std::fflush(stdout);
  if (a.junit) write_junit_of_station_check(*a.junit, config, findings, std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count());
  if (!failed.empty()) throw ProcedureOutcome{2};
}

}  // namespace

void add_station_command(CLI::App& app, const GlobalOptions&) {
  CLI::App* station = app.add_subcommand("station", "The station: check it before its first FAT");
  station->require_subcommand(1);
  auto a = std::make_shared<CheckArgs>();
  CLI::App* check = station->add_subcommand(
      "check",
      "Check a station without moving anything: each device's unit answers (every quantity of its map read), the\n"
      "values are numbers, the watchdog the station arms is in the map (or its absence stated), the soft limits fit\n"
      "what the map's registers hold, the devices' state (faults, axes outside the soft limits), and the LDV\n"
      "enumerates and identifies. Prints a table; exit 0 when the station is usable, 2 naming what is not.");
  add_bench_options(check, *a);
  check->add_flag("--no-ldv", a->no_ldv, "Do not look for the LDV (a bench being wired before its DUT)");
  check->add_option("--ldv-serial", a->ldv_serial, "The LDV with this serial number (needed when more than one is connected)")->check(kSerialField);
  check->add_option("--sim-config", a->sim_config, "--sim: the simulated bench's configuration (as for sim-bench)")->check(CLI::ExistingFile);
  add_junit_option(check, a->junit);
  check->callback([a] {
    std::string station_id;
    with_junit_of_errors(a->junit, "station check", "station_check", station_id, [&] { check_the_station(*a, station_id); });
  });
}

}  // namespace ldvrig::app
