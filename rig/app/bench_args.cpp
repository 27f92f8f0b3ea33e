#include "bench_args.hpp"

#include <memory>
#include <stdexcept>

#include "bench_wait_option.hpp"
#include "simulated_bench.hpp"

namespace ldvrig::app {

void add_bench_options(CLI::App* cmd, BenchArgs& a) {
  auto* st = cmd->add_option("--station", a.station, "Station configuration (TOML)")->check(CLI::ExistingFile);
  auto* sim = cmd->add_flag("--sim", a.sim, "Against an in-process simulated bench (Modbus TCP on loopback)");
  st->excludes(sim);
  cmd->add_flag("--json", a.json, "Print the result as JSON, for machines");
}

void add_controlling_bench_options(CLI::App* cmd, BenchArgs& a) {
  add_bench_options(cmd, a);
  add_wait_for_bench_option(cmd, a.wait_for_bench_s);
}

void with_bench(const BenchArgs& a, rig::SessionMode mode, const std::function<void(rig::BenchSession&, bool simulated)>& work,
                const std::function<void(const rig::StationConfig&)>& refuse) {
  if (!a.sim && !a.station) throw std::invalid_argument("say which bench: --station FILE or --sim");
  std::unique_ptr<SimulatedBench> sim;
  if (a.sim) sim = std::make_unique<SimulatedBench>();
  const rig::StationConfig station = sim ? sim->station() : rig::StationConfig::load(*a.station);
  if (refuse) refuse(station);
  rig::BenchSession session(station, mode, bench_wait_of(a.wait_for_bench_s));
  work(session, a.sim);
}

}  // namespace ldvrig::app
