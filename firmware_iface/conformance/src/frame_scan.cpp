#include "ldvrig/conformance/frame_scan.hpp"

#include "ldvd/crc32.h"

namespace ldvrig::conformance {

namespace {

std::uint32_t u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) | (static_cast<std::uint32_t>(p[2]) << 16) |
         (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint16_t u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }

constexpr std::size_t kFrame = 32;

}  // namespace

void FrameScan::add(std::span<const std::uint8_t> transfer) {
  std::vector<std::uint8_t> bytes(carry_);
  bytes.insert(bytes.end(), transfer.begin(), transfer.end());
  const auto carried = static_cast<std::ptrdiff_t>(carry_.size());
  std::size_t p = 0;
  while (p + kFrame <= bytes.size()) {
    const std::uint8_t* f = bytes.data() + p;
    if (f[0] != 0x5A || f[1] != 0xA5) {
      ++p;
      ++bytes_passed_over;
      continue;
    }
    ScannedFrame s;
    s.transfer = transfers;
    s.offset = static_cast<std::ptrdiff_t>(p) - carried;
    s.major = f[2];
    s.minor = f[3];
    s.sequence = u32(f + 4);
    s.timestamp_us = u32(f + 8);
    s.count1 = u32(f + 12);
    s.count2 = u32(f + 16);
    s.quality1 = f[20];
    s.quality2 = f[21];
    s.flags = u16(f + 22);
    s.resolution_mhz = u16(f + 24);
    s.reserved = u16(f + 26);
    s.crc_ok = ldvd_crc32(f, 28) == u32(f + 28);
    frames.push_back(s);
    p += kFrame;
  }
  carry_.assign(bytes.begin() + static_cast<std::ptrdiff_t>(p), bytes.end());
  ++transfers;
}

}  // namespace ldvrig::conformance
