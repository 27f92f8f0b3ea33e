#pragma once
// A capture from the LDV: seconds * rate frames, streamed to a file in the drive format's ldv.csv
// (t on the host's monotonic clock, v1 and v2 = lambda * f_D / 2, valid) with the frame's quality,
// flags and sequence number after it. Written as it arrives, so that a capture that ends early (a
// disconnect, a timeout, Ctrl-C) keeps every frame it got.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "ldvrig/firmware_iface/ldv_stream.hpp"

namespace ldvrig::rig {

struct CaptureRequest {
  double seconds = 10.0;
  std::uint32_t rate_hz = 1000;
  std::filesystem::path out;
};

struct CaptureResult {
  std::uint64_t frames = 0;  // written
  std::uint64_t expected = 0;
  double wall_s = 0.0;
  firmware_iface::StreamStats stream;
  std::optional<std::string> error;  // why it ended early

  std::string summary() const;  // "20000 frames in 2.00 s (10000 Hz): 0 gaps, 0 CRC errors, 0 overflow, 0 stalls"
};

// Progress: the fraction done and a line of figures for a progress bar.
using CaptureProgress = std::function<void(double fraction, const std::string& figures)>;

// Captures from an open LDV. Throws Aborted on SIGINT or SIGTERM after telling the device to stop;
// the file keeps what came before.
CaptureResult capture_ldv(firmware_iface::LdvDevice& ldv, const CaptureRequest& request, const CaptureProgress& progress,
                          const firmware_iface::StreamConfig& stream_config = {});

}  // namespace ldvrig::rig
