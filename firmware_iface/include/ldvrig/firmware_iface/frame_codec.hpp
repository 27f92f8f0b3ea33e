#pragma once
// The stream's frames (PROTOCOL.md, "The stream"): 32 bytes, little-endian, a sync word, the
// protocol version, a sequence number, the device's microsecond clock, each probe's Doppler
// frequency and signal quality, status flags, and a CRC-32 over the rest. One codec for the host
// and the emulated LDV. The decoder takes the stream in pieces of any size, resynchronizes after
// corruption, and counts what it met.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace ldvrig::firmware_iface {

enum FrameFlag : std::uint16_t {
  kSignalLost1 = 1U << 0,
  kSignalLost2 = 1U << 1,
  kSaturated1 = 1U << 2,
  kSaturated2 = 1U << 3,
  kOverTemperature = 1U << 4,
  kTestPattern = 1U << 5,
};

struct Frame {
  static constexpr std::size_t kSize = 32;
  static constexpr std::uint8_t kSync0 = 0x5A, kSync1 = 0xA5;

  std::uint8_t version_major = 1;
  std::uint8_t version_minor = 0;
  std::uint32_t sequence = 0;
  std::uint32_t device_time_us = 0;  // wraps every 2^32 us (71.6 min)
  std::int32_t doppler1 = 0;         // counts of frequency_lsb_mhz; signed: the sign is the direction
  std::int32_t doppler2 = 0;
  std::uint8_t quality1 = 0;         // 0 none .. 255 best
  std::uint8_t quality2 = 0;
  std::uint16_t flags = 0;
  std::uint16_t frequency_lsb_mhz = 1000;

  // No probe lost its signal or saturated: both speeds can be used.
  bool usable() const { return (flags & (kSignalLost1 | kSignalLost2 | kSaturated1 | kSaturated2)) == 0; }
  double doppler1_hz() const { return doppler1 * (frequency_lsb_mhz * 1e-3); }
  double doppler2_hz() const { return doppler2 * (frequency_lsb_mhz * 1e-3); }
  bool operator==(const Frame&) const = default;
};

// CRC-32/ISO-HDLC (zlib's and gzip's crc32: polynomial 0x04C11DB7 reflected, init and final xor 0xFFFFFFFF).
std::uint32_t crc32_of(std::span<const std::uint8_t> bytes);

std::array<std::uint8_t, Frame::kSize> encode_frame(const Frame& f);

struct DecoderCounters {
  std::uint64_t frames = 0;         // valid frames handed out
  std::uint64_t crc_errors = 0;     // frames whose CRC failed
  std::uint64_t bytes_skipped = 0;  // bytes passed over while looking for a sync word
  std::uint64_t gaps = 0;           // places where sequence numbers jumped
  std::uint64_t missing = 0;        // sequence numbers never seen
};

class FrameDecoder {
 public:
  // Decodes what it can of the stream so far and appends the frames to out. Throws
  // ProtocolError at the first valid frame of another protocol major version.
  void feed(std::span<const std::uint8_t> bytes, std::vector<Frame>& out);
  const DecoderCounters& counters() const { return counters_; }

 private:
  std::size_t decode(std::span<const std::uint8_t> bytes, std::vector<Frame>& out);  // returns bytes used
  void count_sequence(std::uint32_t sequence);

  std::vector<std::uint8_t> carry_;  // the start of a frame that the next piece completes
  DecoderCounters counters_;
  bool have_sequence_ = false;
  std::uint32_t next_sequence_ = 0;
  std::uint64_t position_ = 0;       // of the stream, in bytes, at the start of the current piece
  std::uint64_t last_crc_error_at_ = 0;
  bool had_crc_error_ = false;
};

}  // namespace ldvrig::firmware_iface
