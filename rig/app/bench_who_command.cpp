// ldvrig bench who: who controls a station's bench and who waits for it, from the lock files and
// the queue (rig/bench/bench_queue.hpp). Reads only: it takes no lock and writes nothing, so that
// looking never delays a session that takes the bench.
#include <fmt/format.h>

#include <map>

#include "commands.hpp"
#include "ldvrig/rig/bench/bench_lock.hpp"
#include "ldvrig/rig/bench/bench_queue.hpp"
#include "ldvrig/rig/bench/station_config.hpp"

namespace ldvrig::app {

namespace {

struct WhoArgs {
  std::filesystem::path station;
  bool json = false;
};

nlohmann::json claimant_of(const rig::BenchClaimant& c) {
  return {{"pid", c.pid}, {"user", c.user}, {"command", c.command}, {"since", c.since}};
}

void print_who(const WhoArgs& a) {
  const rig::StationConfig station = rig::StationConfig::load(a.station);
  std::vector<rig::LinkConfig> links;
  for (const rig::DeviceConfig* d : station.devices()) links.push_back(d->link);
  const std::vector<std::string> locks = rig::lock_file_names(links);
  const std::filesystem::path dir = station.lock_dir.empty() ? rig::default_lock_dir() : station.lock_dir;
  const rig::BenchOccupancy o = rig::bench_occupancy(locks, dir);
  // A holder holds every lock of the bench, once each: one line per process.
  std::vector<rig::BenchClaimant> holders;
  for (const rig::BenchClaimant& h : o.holders) {
    if (!h.alive) continue;  // a file left by a holder that was killed: no one holds it
    bool seen = false;
    for (const auto& k : holders) seen = seen || k.pid == h.pid;
    if (!seen) holders.push_back(h);
  }
  std::vector<rig::BenchClaimant> queue;
  for (const rig::BenchClaimant& q : o.queue)
    if (q.alive) queue.push_back(q);
  if (a.json) {
    nlohmann::json j{{"station", station.id}, {"lock_dir", dir.string()}, {"locks", locks}, {"holder", nullptr},
                     {"holders", nlohmann::json::array()}, {"queue", nlohmann::json::array()}};
    for (const auto& h : holders) j["holders"].push_back(claimant_of(h));
    if (!holders.empty()) j["holder"] = claimant_of(holders.front());
    for (std::size_t i = 0; i < queue.size(); ++i) {
      nlohmann::json q = claimant_of(queue[i]);
      q["position"] = i + 1;
      j["queue"].push_back(q);
    }
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("bench of station {} ({}; locks in {})\n", station.id, station.file.string(), dir.string());
  if (holders.empty()) fmt::print("free: no session controls it\n");
  for (const auto& h : holders) fmt::print("held by {}\n", h.describe());
  if (queue.empty()) {
    fmt::print("no one waits for it\n");
  } else {
    fmt::print("waiting, in the order they will get it:\n");
    for (std::size_t i = 0; i < queue.size(); ++i) fmt::print("  {}. {}\n", i + 1, queue[i].describe());
  }
}

}  // namespace

void add_bench_command(CLI::App& app, const GlobalOptions&) {
  CLI::App* bench = app.add_subcommand("bench", "The bench as sessions share it: who controls it, who waits");
  bench->require_subcommand(1);
  auto a = std::make_shared<WhoArgs>();
  CLI::App* who = bench->add_subcommand(
      "who", "Who controls the station's bench (pid, user, command, since) and who waits for it (--wait-for-bench), in\n"
             "the order they will get it. Reads the lock files and the queue only: takes no lock, writes nothing");
  who->add_option("--station", a->station, "Station configuration (TOML)")->required()->check(CLI::ExistingFile);
  who->add_flag("--json", a->json, "Print it as JSON, for machines");
  who->callback([a] { print_who(*a); });
}

}  // namespace ldvrig::app
