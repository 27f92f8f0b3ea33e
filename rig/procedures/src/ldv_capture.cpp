#include "ldvrig/rig/procedures/ldv_capture.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "ldvrig/rig/bench/interrupt.hpp"

namespace ldvrig::rig {

namespace fw = firmware_iface;

namespace {

std::string figures(const CaptureResult& r) {
  const fw::DecoderCounters& d = r.stream.decoder;
  return fmt::format("{} gaps ({} frames missing), {} CRC errors, {} overflow, {} stalls", d.gaps, d.missing, d.crc_errors,
                     r.stream.overflow, r.stream.stalls);
}

}  // namespace

std::string CaptureResult::summary() const {
  return fmt::format("{} of {} frames in {:.2f} s ({:.0f} Hz): {}; device clock {}", frames, expected, wall_s,
                     wall_s > 0 ? static_cast<double>(frames) / wall_s : 0.0, figures(*this),
                     stream.drift_ppm ? fmt::format("{:+.1f} ppm", *stream.drift_ppm) : "drift not yet known (under 10 s)");
}

CaptureResult capture_ldv(fw::LdvDevice& ldv, const CaptureRequest& request, const CaptureProgress& progress,
                          const fw::StreamConfig& stream_config) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(std::fopen(request.out.c_str(), "w"), &std::fclose);
  if (!out) throw std::runtime_error(request.out.string() + ": cannot write");
  std::fputs("t,v1,v2,valid,quality1,quality2,flags,sequence\n", out.get());
  const double half_lambda = ldv.identity().wavelength_nm * 1e-9 / 2.0;

  CaptureResult result;
  result.expected = static_cast<std::uint64_t>(std::llround(request.seconds * request.rate_hz));
  ldv.set_rate(request.rate_hz);
  fw::LdvStream stream(ldv, stream_config);
  ldv.start_stream();
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start;
  fw::TimedFrame t;
  fmt::memory_buffer line;
  try {
    while (result.frames < result.expected) {
      throw_if_interrupted();
      if (!stream.pop(t)) {
        if (stream.ended() && !stream.pop(t)) break;  // drained: every frame that came is written
        if (!stream.ended()) {
          std::this_thread::sleep_for(std::chrono::microseconds(500));  // the consumer's polling period
          continue;
        }
      }
      const fw::Frame& f = t.frame;
      line.clear();
      fmt::format_to(std::back_inserter(line), "{:.6f},{:.7f},{:.7f},{},{},{},{},{}\n", t.host_time_s, half_lambda * f.doppler1_hz(),
                     half_lambda * f.doppler2_hz(), f.usable() ? 1 : 0, f.quality1, f.quality2, f.flags, f.sequence);
      std::fwrite(line.data(), 1, line.size(), out.get());
      ++result.frames;
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::milliseconds(200)) {
        last_progress = now;
        result.stream = stream.stats();
        const double elapsed = std::chrono::duration<double>(now - start).count();
        progress(static_cast<double>(result.frames) / static_cast<double>(result.expected),
                 fmt::format("{:.0f} Hz  frames {}  CRC errors {}  gaps {}", static_cast<double>(result.frames) / elapsed,
                             result.frames, result.stream.decoder.crc_errors, result.stream.decoder.gaps));
      }
    }
  } catch (const Aborted&) {
    try {
      ldv.stop_stream();
    } catch (const std::exception&) {
    }
    throw;
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.error = stream.error();
  if (!result.error) ldv.stop_stream();
  result.stream = stream.stats();
  if (std::fflush(out.get()) != 0) throw std::runtime_error(request.out.string() + ": write failed");
  return result;
}

}  // namespace ldvrig::rig
