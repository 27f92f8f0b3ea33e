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

#include <nlohmann/json.hpp>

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
  // The device's own dropped-frame counter (GET_STATUS) before the stream started and after it
  // stopped; unknown where the device could not be asked (it was unplugged, say).
  std::optional<std::uint32_t> device_dropped_before, device_dropped_after;
  std::optional<std::string> error;  // why it ended early

  // Frames the device dropped during the capture, where both counts are known.
  std::optional<std::uint64_t> device_dropped() const;
  // "20000 of 20000 frames in 2.00 s (10000 Hz): 0 bytes passed over, 0 CRC errors, 0 gaps (0 frames
  // missing), 0 host queue overflow, 0 endpoint halts, 0 dropped by the device; device clock +40.1 ppm"
  std::string summary() const;
  nlohmann::json json(const std::filesystem::path& out) const;  // the same, for `ldv capture --json`
};

// Progress: the fraction done and a line of figures for a progress bar.
using CaptureProgress = std::function<void(double fraction, const std::string& figures)>;

// Captures from an open LDV. Throws Aborted on SIGINT or SIGTERM after telling the device to stop;
// the file keeps what came before.
CaptureResult capture_ldv(firmware_iface::LdvDevice& ldv, const CaptureRequest& request, const CaptureProgress& progress,
                          const firmware_iface::StreamConfig& stream_config = {});

}  // namespace ldvrig::rig
