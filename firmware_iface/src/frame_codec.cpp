#include "ldvrig/firmware_iface/frame_codec.hpp"

#include <isa-l/crc.h>

#include "ldvrig/firmware_iface/little_endian.hpp"
#include "ldvrig/firmware_iface/protocol.hpp"

namespace ldvrig::firmware_iface {

namespace {
constexpr std::size_t kCrcAt = 28;
}  // namespace

// ISA-L's folding CRC (PCLMULQDQ where the CPU has it): 8 ns per 28-byte frame here against
// zlib's 57, which was most of the decoder's time (docs/benchmarks.md).
std::uint32_t crc32_of(std::span<const std::uint8_t> bytes) {
  return crc32_gzip_refl(0, bytes.data(), bytes.size());
}

std::array<std::uint8_t, Frame::kSize> encode_frame(const Frame& f) {
  std::array<std::uint8_t, Frame::kSize> b{};
  b[0] = Frame::kSync0;
  b[1] = Frame::kSync1;
  b[2] = f.version_major;
  b[3] = f.version_minor;
  put_le(&b[4], f.sequence);
  put_le(&b[8], f.device_time_us);
  put_le(&b[12], f.doppler1);
  put_le(&b[16], f.doppler2);
  b[20] = f.quality1;
  b[21] = f.quality2;
  put_le(&b[22], f.flags);
  put_le(&b[24], f.frequency_lsb_mhz);
  put_le(&b[kCrcAt], crc32_of(std::span(b).first(kCrcAt)));
  return b;
}

void FrameDecoder::count_sequence(std::uint32_t sequence) {
  if (have_sequence_ && sequence != next_sequence_) {
    ++counters_.gaps;
    counters_.missing += static_cast<std::uint32_t>(sequence - next_sequence_);  // modulo 2^32: the counter wraps
  }
  have_sequence_ = true;
  next_sequence_ = sequence + 1;
}

std::size_t FrameDecoder::decode(std::span<const std::uint8_t> b, std::vector<Frame>& out) {
  std::size_t i = 0;
  while (b.size() - i >= Frame::kSize) {
    const std::uint8_t* p = b.data() + i;
    if (p[0] != Frame::kSync0 || p[1] != Frame::kSync1) {
      ++i;
      ++counters_.bytes_skipped;
      continue;
    }
    if (get_le<std::uint32_t>(p + kCrcAt) != crc32_of({p, kCrcAt})) {
      // One corrupted frame counts once, whatever false sync words its bytes hold.
      const std::uint64_t at = position_ + i;
      if (!had_crc_error_ || at >= last_crc_error_at_ + Frame::kSize) {
        ++counters_.crc_errors;
        last_crc_error_at_ = at;
        had_crc_error_ = true;
      }
      ++i;
      ++counters_.bytes_skipped;
      continue;
    }
    Frame f;
    f.version_major = p[2];
    f.version_minor = p[3];
    check_protocol_version(f.version_major, f.version_minor);
    f.sequence = get_le<std::uint32_t>(p + 4);
    f.device_time_us = get_le<std::uint32_t>(p + 8);
    f.doppler1 = get_le<std::int32_t>(p + 12);
    f.doppler2 = get_le<std::int32_t>(p + 16);
    f.quality1 = p[20];
    f.quality2 = p[21];
    f.flags = get_le<std::uint16_t>(p + 22);
    f.frequency_lsb_mhz = get_le<std::uint16_t>(p + 24);
    count_sequence(f.sequence);
    out.push_back(f);
    ++counters_.frames;
    i += Frame::kSize;
  }
  return i;
}

void FrameDecoder::feed(std::span<const std::uint8_t> bytes, std::vector<Frame>& out) {
  if (carry_.empty()) {  // the usual case: transfers hold whole frames, nothing is copied
    const std::size_t used = decode(bytes, out);
    carry_.assign(bytes.begin() + static_cast<std::ptrdiff_t>(used), bytes.end());
    position_ += used;
    return;
  }
  carry_.insert(carry_.end(), bytes.begin(), bytes.end());
  const std::size_t used = decode(carry_, out);
  carry_.erase(carry_.begin(), carry_.begin() + static_cast<std::ptrdiff_t>(used));
  position_ += used;
}

}  // namespace ldvrig::firmware_iface
