#include "ldvrig/rig/records/run_id.hpp"

#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <random>

#include <fmt/format.h>

namespace ldvrig::rig {

std::string new_uuid_v7() {
  const auto ms = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  // Seeded from the kernel's entropy, again in a child after fork(): two processes never share a sequence.
  thread_local std::mt19937_64 rng;
  thread_local pid_t seeded_in = 0;
  if (seeded_in != getpid()) {
    std::random_device dev;
    rng.seed((static_cast<std::uint64_t>(dev()) << 32) ^ dev());
    seeded_in = getpid();
  }
  std::array<std::uint8_t, 16> b{};
  for (int i = 0; i < 6; ++i) b[i] = static_cast<std::uint8_t>(ms >> (40 - 8 * i));
  const std::uint64_t r1 = rng(), r2 = rng();
  for (int i = 6; i < 16; ++i) b[i] = static_cast<std::uint8_t>((i < 8 ? r1 : r2) >> (8 * (i % 8)));
  b[6] = static_cast<std::uint8_t>(0x70 | (b[6] & 0x0F));  // version 7
  b[8] = static_cast<std::uint8_t>(0x80 | (b[8] & 0x3F));  // variant 10
  std::string hex;
  for (int i = 0; i < 16; ++i) {
    if (i == 4 || i == 6 || i == 8 || i == 10) hex += '-';
    hex += fmt::format("{:02x}", b[i]);
  }
  return hex;
}

std::string new_run_id(const std::string& kind, const std::string& dut_serial) { return kind + "-" + dut_serial + "-" + new_uuid_v7(); }

}  // namespace ldvrig::rig
