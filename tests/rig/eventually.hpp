#pragma once
// Waiting on a condition in a test: polled every 10 ms, with a bound, never a bare sleep.
#include <chrono>
#include <functional>
#include <thread>

namespace ldvrig::test {

// Waits, with a bound (10 s unless told), until pred() holds.
inline bool eventually(const std::function<bool()>& pred, std::chrono::seconds bound = std::chrono::seconds(10)) {
  const auto deadline = std::chrono::steady_clock::now() + bound;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace ldvrig::test
