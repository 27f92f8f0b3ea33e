#pragma once
// What every command that works on the bench by hand takes: --station FILE or --sim, and --json;
// and the one way such a command opens the bench (with_bench).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <optional>

#include "ldvrig/rig/bench/bench_session.hpp"

namespace ldvrig::app {

struct BenchArgs {
  std::optional<std::filesystem::path> station;
  bool sim = false;
  bool json = false;
  std::optional<double> wait_for_bench_s;  // a controlling command's --wait-for-bench
};

void add_bench_options(CLI::App* cmd, BenchArgs& a);
// A command that controls the bench also takes --wait-for-bench (a read-only one never queues).
void add_controlling_bench_options(CLI::App* cmd, BenchArgs& a);

// Runs work on a session of the configured or simulated bench, once refuse(station) has passed:
// a command the soft limits refuse opens no session and sends nothing. A status command's session
// is read-only: it writes nothing (no watchdog, no heartbeat, no stop).
void with_bench(const BenchArgs& a, rig::SessionMode mode, const std::function<void(rig::BenchSession&, bool simulated)>& work,
                const std::function<void(const rig::StationConfig&)>& refuse = {});

}  // namespace ldvrig::app
