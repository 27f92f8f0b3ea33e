#include "ldvrig/rig/bench/bench_session.hpp"

#include <cstdio>
#include <exception>
#include <functional>
#include <stdexcept>

#include <fmt/format.h>

namespace ldvrig::rig {

namespace {
// A controller locks every link. A reader locks its serial lines only: a serial port has one user
// at a time (two processes on one tty take each other's bytes), while a TCP device answers each
// connection on its own.
std::vector<LinkConfig> locked_links(const StationConfig& c, SessionMode mode) {
  std::vector<LinkConfig> links;
  for (const DeviceConfig* d : c.devices())
    if (mode != SessionMode::kReadOnly || d->link.transport == LinkConfig::Transport::kRtu) links.push_back(d->link);
  return links;
}

// A controller waits as it was asked to, in the queue; a stop and a reader never queue (a stop must
// not wait behind waiters, and a reader does not wait at all).
BenchWait wait_of(SessionMode mode, BenchWait wait) {
  if (mode != SessionMode::kControl) {
    wait = BenchWait{};
    wait.queue = BenchWait::Queue::kBypass;
  }
  return wait;
}
}  // namespace

BenchSession::BenchSession(const StationConfig& c, SessionMode mode, const BenchWait& wait)
    : mode_(mode),
      lock_(locked_links(c, mode).empty()
                ? nullptr
                : std::make_unique<BenchLock>(locked_links(c, mode), c.lock_dir, this_command_line(), wait_of(mode, wait))),
      config_(c), uncaught_at_start_(std::uncaught_exceptions()) {
  for (const DeviceConfig* d : config_.devices()) {
    std::shared_ptr<ModbusLine> shared;
    for (const auto& earlier : devices_)
      if (ModbusLine::same_wire(earlier->config.link, d->link)) shared = earlier->link.line();
    devices_.push_back(std::unique_ptr<Device>(new Device{*d, RegisterMap::load(d->map), ModbusLink(d->link, shared)}));
  }
  if (config_.io) io_ = &find("io");
  // Before anything is written: a controlling session does not start while an interlock is open.
  if (mode_ == SessionMode::kControl && has_interlocks()) {
    const InterlockReading now = interlocks();
    if (!now.all_hold())
      throw InterlockOpen(fmt::format("{}: the bench may not move, and nothing was written; close it (or release the emergency stop), then "
                                      "run the command again (ldvrig station check reads the interlocks)",
                                      now.describe_open()));
    monitor_ = std::make_unique<InterlockMonitor>(io_->link, io_->map, config_.interlocks);
  }
  Device& first = *devices_[0];
  stage_ = config_.per_axis()
               ? std::make_unique<Stage>(AxisDrive{first.link, first.map, ""}, AxisDrive{devices_[1]->link, devices_[1]->map, ""},
                                         config_.tilt, config_.rotation)
               : std::make_unique<Stage>(first.link, first.map, config_.tilt, config_.rotation);
  Device& belt = find("belt");
  belt_ = std::make_unique<Belt>(belt.link, belt.map, config_.belt_limits);
  const std::chrono::duration<double> poll(c.waits.poll_period_s);
  stage_->set_poll_period(poll);
  belt_->set_poll_period(poll);
  // A drive whose own time-out ran out after the last session (nothing disarms a drive's parameter)
  // reports it as a fault: cleared here, and said, before the heartbeats keep it fed.
  if (mode_ != SessionMode::kReadOnly)
    for (StageAxis a : {StageAxis::kTilt, StageAxis::kRotation})
      if (stage_->clear_watchdog_trip(a))
        std::fprintf(stderr, "ldvrig: %s axis: cleared the drive's communication time-out alarm left since the last session\n",
                     axis_name(a));
  for (const auto& d : devices_) {
    if (mode_ == SessionMode::kReadOnly)
      d->link.refuse_writes();
    else if (d->config.watchdog_s > 0.0 && Heartbeat::supported(d->map))
      heartbeats_.push_back(std::make_unique<Heartbeat>(d->link, d->map, d->config.watchdog_s));
  }
  if (mode_ != SessionMode::kReadOnly && config_.stack_light) {
    light_ = std::make_unique<StackLight>(io_->link, io_->map, *config_.stack_light);
    // Yellow for work, not for a stop, which must not wait for a module that may not answer; a light
    // that cannot be set keeps no session from starting.
    if (mode_ == SessionMode::kControl) set_light(LightState::kRunning);
  }
}

BenchSession::Device& BenchSession::find(const std::string& section) {
  const DeviceConfig& wanted = config_.device(section);  // throws naming the station's devices
  for (const auto& d : devices_)
    if (&d->config == &wanted) return *d;
  throw std::logic_error("no link for the device " + section);
}

MappedDevice BenchSession::device(const std::string& section) {
  Device& d = find(section);
  return MappedDevice(d.link, d.map);
}

BenchSession::~BenchSession() {
  // An interlock that tripped after the work's last wait still gets the bench stopped and the light red.
  if (std::uncaught_exceptions() > uncaught_at_start_ || interlock_trip()) {
    for (const std::string& e : safe_stop()) std::fprintf(stderr, "ldvrig: emergency stop: %s\n", e.c_str());
    set_light(LightState::kFault);
  }
  if (light_) light_->leave_safe();
}

InterlockReading BenchSession::interlocks() {
  if (!has_interlocks()) return {};
  MappedDevice io(io_->link, io_->map);
  return read_interlocks(io, config_.interlocks);
}

std::optional<InterlockTrip> BenchSession::interlock_trip() const { return monitor_ ? monitor_->trip() : std::nullopt; }

void BenchSession::set_light(LightState state) noexcept {
  if (!light_) return;
  try {
    light_->show(state);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldvrig: warning: the stack light could not be set: %s\n", e.what());
  }
}

void BenchSession::check_heartbeats() const {
  for (const auto& h : heartbeats_)
    if (const std::string lost = h->lost(); !lost.empty()) throw HeartbeatLost(lost);
}

std::vector<std::string> BenchSession::safe_stop() {
  std::vector<std::string> errors;
  if (mode_ == SessionMode::kReadOnly) return errors;
  const auto attempt = [&](auto&& step) {
    try {
      step();
    } catch (const std::exception& e) {
      errors.emplace_back(e.what());
    }
  };
  attempt([&] { belt_->stop(); });
  attempt([&] { stage_->stop(StageAxis::kTilt); });
  attempt([&] { stage_->stop(StageAxis::kRotation); });
  using namespace std::chrono_literals;
  const auto show = [](double v) { return fmt::format("{:.4f}", v); };
  const auto at_rest = [&](const std::function<double()>& speed, double tolerance, const std::string& what) {
    attempt([&] {
      wait_until_steady(speed, 0.0, tolerance, 100ms, 10s, what, show, OnInterrupt::kCarryOn,
                        std::chrono::duration<double>(config_.waits.poll_period_s));
    });
  };
  at_rest([&] { return belt_->status().speed_mps; }, 0.005, "belt speed (m/s) after the stop");
  for (StageAxis a : {StageAxis::kTilt, StageAxis::kRotation})
    at_rest([&] { return stage_->status(a).velocity_rad_s; }, 1e-4, std::string(axis_name(a)) + " velocity (rad/s) after the stop");
  return errors;
}

}  // namespace ldvrig::rig
