#include "bench_wait_option.hpp"

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

namespace ldvrig::app {

namespace {

constexpr double kLongestWaitS = 7 * 24 * 3600.0;

}  // namespace

double duration_seconds(const std::string& text) {
  const std::string form = "a duration: a number of seconds, or with a unit: 90s, 10min, 2h (at most a week)";
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw std::invalid_argument("'" + text + "' is not " + form);
  }
  const std::string unit = text.substr(used);
  double scale = 0.0;
  if (unit.empty() || unit == "s") scale = 1.0;
  else if (unit == "min" || unit == "m") scale = 60.0;
  else if (unit == "h") scale = 3600.0;
  const double seconds = value * scale;
  if (scale == 0.0 || !std::isfinite(seconds) || seconds < 0.0 || seconds > kLongestWaitS)
    throw std::invalid_argument("'" + text + "' is not " + form);
  return seconds;
}

void add_wait_for_bench_option(CLI::App* cmd, std::optional<double>& seconds) {
  cmd->add_option_function<std::string>(
         "--wait-for-bench", [&seconds](const std::string& text) { seconds = duration_seconds(text); },
         "Wait up to DURATION (90s, 10min, 2h) for the bench while another session controls it, in a queue that\n"
         "serves waiters in the order they came (ldvrig bench who lists it); then exit 2 naming the holder.\n"
         "Without it a busy bench refuses at once")
      ->type_name("DURATION")
      ->check(CLI::Validator(
          [](std::string& text) {
            try {
              (void)duration_seconds(text);
              return std::string();
            } catch (const std::invalid_argument& e) {
              return std::string(e.what());
            }
          },
          "DURATION"));
}

rig::BenchWait bench_wait_of(const std::optional<double>& seconds, std::function<void(const std::string&)> also) {
  rig::BenchWait wait;
  wait.seconds = seconds.value_or(0.0);
  const double bound = wait.seconds;
  const auto say = [also = std::move(also)](const std::string& line) {
    fmt::print(stderr, "ldvrig: {}\n", line);
    std::fflush(stderr);
    if (also) also(line);
  };
  wait.waiting = [bound, say](const std::string& state) { say(fmt::format("waiting for the bench (up to {:.4g} s): it is {}", bound, state)); };
  wait.taken = [say](double waited_s) { say(fmt::format("the bench is ours, after {:.1f} s in its queue", waited_s)); };
  return wait;
}

}  // namespace ldvrig::app
