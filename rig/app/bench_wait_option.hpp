#pragma once
// --wait-for-bench DURATION, on every command that controls the bench (and serve's runs): wait in
// the bench's queue for the session that holds it (rig/bench/bench_queue.hpp) instead of being
// refused; up to DURATION ("90", "90s", "10min", "2h"), then exit 2 naming the holder.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "ldvrig/rig/bench/bench_lock.hpp"

namespace ldvrig::app {

void add_wait_for_bench_option(CLI::App* cmd, std::optional<double>& seconds);
// "90", "90s", "1.5min", "2h" in seconds: finite, 0 to a week; throws std::invalid_argument saying the form.
double duration_seconds(const std::string& text);
// The wait of the option (none: be refused at once); while it waits, it says whom it waits for on
// stderr, and to `also` (the station server's page), where given.
rig::BenchWait bench_wait_of(const std::optional<double>& seconds, std::function<void(const std::string&)> also = {});

}  // namespace ldvrig::app
