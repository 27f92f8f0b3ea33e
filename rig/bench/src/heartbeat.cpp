#include "ldvrig/rig/bench/heartbeat.hpp"

#include <chrono>

namespace ldvrig::rig {

Heartbeat::Heartbeat(ModbusLink& link, const RegisterMap& map, double timeout_s) : device_(link, map), period_s_(timeout_s / 4.0) {
  device_.write("watchdog_timeout", timeout_s);
  thread_ = std::thread([this] { beat(); });
}

Heartbeat::~Heartbeat() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
  try {
    device_.write("watchdog_timeout", 0.0);
  } catch (const std::exception&) {
    // The link is gone: the device's watchdog will stop it, which is what it is for.
  }
}

std::string Heartbeat::error() const {
  const std::lock_guard lock(mutex_);
  return error_;
}

void Heartbeat::beat() {
  std::uint16_t count = 0;
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, std::chrono::duration<double>(period_s_), [this] { return stop_; })) {
    lock.unlock();
    try {
      device_.write("heartbeat", ++count);
    } catch (const std::exception& e) {
      const std::lock_guard error_lock(mutex_);
      if (error_.empty()) error_ = e.what();
    }
    lock.lock();
  }
}

}  // namespace ldvrig::rig
