#pragma once
// The frames in a transfer as the conformance suite reads them: every field as its bits, the CRC's
// verdict kept beside the frame (a frame whose CRC is wrong is still looked at, so that one broken
// rule does not hide behind another), where in the transfer it began, and the bytes passed over
// between frames. A frame that straddles two transfers is taken where it ends, its offset negative.
#include <cstdint>
#include <span>
#include <vector>

namespace ldvrig::conformance {

struct ScannedFrame {
  std::size_t transfer = 0;  // which transfer of the scan
  std::ptrdiff_t offset = 0;  // of its sync word in the transfer (negative: it began in the one before)
  std::uint8_t major = 0, minor = 0;
  std::uint32_t sequence = 0, timestamp_us = 0, count1 = 0, count2 = 0;
  std::uint8_t quality1 = 0, quality2 = 0;
  std::uint16_t flags = 0, resolution_mhz = 0, reserved = 0;
  bool crc_ok = false;
};

struct FrameScan {
  std::vector<ScannedFrame> frames;
  std::size_t bytes_passed_over = 0;  // not in a frame: a sync word was not where one should be
  std::size_t transfers = 0;
  // Adds the frames of one more transfer.
  void add(std::span<const std::uint8_t> transfer);

 private:
  std::vector<std::uint8_t> carry_;  // the end of the last transfer, shorter than a frame
};

}  // namespace ldvrig::conformance
