#include "ldvrig/rig/bench_session.hpp"

#include <cstdio>
#include <exception>

namespace ldvrig::rig {

BenchSession::BenchSession(const StationConfig& c)
    : config_(c), stage_map_(RegisterMap::load(c.stage.map)), belt_map_(RegisterMap::load(c.belt.map)),
      stage_link_(c.stage.link), belt_link_(c.belt.link), stage_(stage_link_, stage_map_, c.tilt, c.rotation),
      belt_(belt_link_, belt_map_, c.belt_limits), uncaught_at_start_(std::uncaught_exceptions()) {
  if (c.stage.watchdog_s > 0.0 && Heartbeat::supported(stage_map_)) stage_heartbeat_.emplace(stage_link_, stage_map_, c.stage.watchdog_s);
  if (c.belt.watchdog_s > 0.0 && Heartbeat::supported(belt_map_)) belt_heartbeat_.emplace(belt_link_, belt_map_, c.belt.watchdog_s);
}

BenchSession::~BenchSession() {
  if (std::uncaught_exceptions() > uncaught_at_start_) {
    for (const std::string& e : safe_stop()) std::fprintf(stderr, "ldvrig: emergency stop: %s\n", e.c_str());
  }
}

std::vector<std::string> BenchSession::safe_stop() {
  std::vector<std::string> errors;
  const auto attempt = [&](auto&& step) {
    try {
      step();
    } catch (const std::exception& e) {
      errors.emplace_back(e.what());
    }
  };
  attempt([&] { belt_.stop(); });
  attempt([&] { stage_.stop(StageAxis::kTilt); });
  attempt([&] { stage_.stop(StageAxis::kRotation); });
  return errors;
}

}  // namespace ldvrig::rig
