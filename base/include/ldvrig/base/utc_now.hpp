#pragma once
// The wall clock as records, lock files and JUnit files write it: UTC, ISO 8601, to the second.
#include <chrono>
#include <ctime>
#include <string>

namespace ldvrig::base {

// "2026-12-13T04:15:02Z"; without the zone ("2026-12-13T04:15:02", JUnit's schema) where asked.
inline std::string utc_now_text(bool with_zone = true) {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, with_zone ? "%Y-%m-%dT%H:%M:%SZ" : "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

}  // namespace ldvrig::base
