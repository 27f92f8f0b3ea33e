// The frame codec: the image PROTOCOL.md specifies, round trips, and a decoder that takes the
// stream in any pieces, resynchronizes after corruption and counts what it met.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string_view>

#include "ldvrig/firmware_iface/frame_codec.hpp"
#include "ldvrig/firmware_iface/protocol.hpp"

using namespace ldvrig::firmware_iface;

namespace {

Frame frame(std::uint32_t sequence) {
  Frame f;
  f.sequence = sequence;
  f.device_time_us = 1000u * sequence + 7u;
  f.doppler1 = 5'000'000 + static_cast<std::int32_t>(sequence);
  f.doppler2 = -4'999'000 - static_cast<std::int32_t>(sequence);
  f.quality1 = 200;
  f.quality2 = 201;
  f.flags = kOverTemperature;
  return f;
}

std::vector<std::uint8_t> stream_of(std::uint32_t first, std::uint32_t count) {
  std::vector<std::uint8_t> s;
  for (std::uint32_t i = 0; i < count; ++i) {
    const auto b = encode_frame(frame(first + i));
    s.insert(s.end(), b.begin(), b.end());
  }
  return s;
}

std::vector<Frame> decode_all(FrameDecoder& d, const std::vector<std::uint8_t>& bytes) {
  std::vector<Frame> out;
  d.feed(bytes, out);
  return out;
}

}  // namespace

TEST(FrameCodec, TheCrcIsCrc32IsoHdlc) {
  const std::string_view check = "123456789";
  EXPECT_EQ(crc32_of({reinterpret_cast<const std::uint8_t*>(check.data()), check.size()}), 0xCBF43926u);
}

TEST(FrameCodec, TheImageIsTheDocumentedOne) {
  const auto b = encode_frame(frame(0x01020304));
  EXPECT_EQ(b[0], 0x5A);
  EXPECT_EQ(b[1], 0xA5);
  EXPECT_EQ(b[2], 1);  // protocol 1.0
  EXPECT_EQ(b[3], 0);
  EXPECT_EQ((std::vector<std::uint8_t>{b[4], b[5], b[6], b[7]}), (std::vector<std::uint8_t>{4, 3, 2, 1}));  // little-endian
  EXPECT_EQ(b[20], 200);
  EXPECT_EQ(b[22], kOverTemperature);
  EXPECT_EQ(b[24] | (b[25] << 8), 1000);  // 1 Hz per count
  const std::uint32_t crc = b[28] | (b[29] << 8) | (b[30] << 16) | (static_cast<std::uint32_t>(b[31]) << 24);
  EXPECT_EQ(crc, crc32_of(std::span(b).first(28)));
}

TEST(FrameCodec, FramesRoundTrip) {
  FrameDecoder d;
  const auto out = decode_all(d, stream_of(10, 5));
  ASSERT_EQ(out.size(), 5u);
  for (std::uint32_t i = 0; i < 5; ++i) EXPECT_EQ(out[i], frame(10 + i));
  EXPECT_DOUBLE_EQ(out[0].doppler1_hz(), 5'000'010.0);
}

TEST(FrameCodec, AStreamCutAnywhereDecodesTheSame) {
  const auto bytes = stream_of(0, 9);
  for (std::size_t cut = 0; cut <= bytes.size(); ++cut) {
    FrameDecoder d;
    std::vector<Frame> out;
    d.feed(std::span(bytes).first(cut), out);
    d.feed(std::span(bytes).subspan(cut), out);
    ASSERT_EQ(out.size(), 9u) << "cut at " << cut;
    EXPECT_EQ(out.back(), frame(8));
  }
}

TEST(FrameCodec, ACorruptedFrameCountsOnceAndItsNeighboursSurvive) {
  auto bytes = stream_of(0, 6);
  bytes[2 * Frame::kSize + 13] ^= 0x40;  // inside frame 2's Doppler field
  FrameDecoder d;
  const auto out = decode_all(d, bytes);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(out[1].sequence, 1u);
  EXPECT_EQ(out[2].sequence, 3u);
  EXPECT_EQ(d.counters().crc_errors, 1u);
  EXPECT_EQ(d.counters().gaps, 1u);
  EXPECT_EQ(d.counters().missing, 1u);
}

TEST(FrameCodec, GarbageBetweenFramesIsSkippedAndCounted) {
  auto bytes = stream_of(0, 2);
  const std::vector<std::uint8_t> garbage{0x5A, 0xA5, 0x00, 0x11, 0x5A, 0x99, 0x13};
  bytes.insert(bytes.begin() + Frame::kSize, garbage.begin(), garbage.end());
  const auto more = stream_of(2, 2);
  bytes.insert(bytes.end(), more.begin(), more.end());
  FrameDecoder d;
  const auto out = decode_all(d, bytes);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(d.counters().bytes_skipped, garbage.size());
  EXPECT_EQ(d.counters().gaps, 0u);
}

TEST(FrameCodec, TheSequenceCounterWrapsWithoutAGap) {
  FrameDecoder d;
  const auto out = decode_all(d, stream_of(0xFFFFFFFEu, 4));
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[2].sequence, 0u);
  EXPECT_EQ(d.counters().gaps, 0u);
}

TEST(FrameCodec, AFrameOfAnotherMajorVersionIsRefused) {
  Frame f = frame(1);
  f.version_major = 2;
  const auto b = encode_frame(f);
  FrameDecoder d;
  std::vector<Frame> out;
  EXPECT_THAT([&] { d.feed(b, out); }, ::testing::ThrowsMessage<ProtocolError>(::testing::HasSubstr("speaks protocol 2.0")));
}

TEST(Protocol, IdentityAndStatusRoundTrip) {
  Identity id;
  id.serial = "LDV-0042";
  id.firmware_version = "2.3.1";
  id.factory_dtheta1_deg = -1.21587f;
  const Identity back = Identity::decode(id.encode());
  EXPECT_EQ(back.serial, "LDV-0042");
  EXPECT_EQ(back.firmware_version, "2.3.1");
  EXPECT_FLOAT_EQ(back.factory_dtheta1_deg, -1.21587f);
  DeviceStatus s;
  s.frames_sent = 123456;
  s.streaming = true;
  s.temperature_c = -12.34;
  const DeviceStatus t = DeviceStatus::decode(s.encode());
  EXPECT_EQ(t.frames_sent, 123456u);
  EXPECT_TRUE(t.streaming);
  EXPECT_FALSE(t.test_pattern);
  EXPECT_NEAR(t.temperature_c, -12.34, 1e-9);
}

TEST(Protocol, AShortOrForeignIdentityIsAClearError) {
  const auto b = Identity{}.encode();
  EXPECT_THAT([&] { Identity::decode(std::span(b).first(20)); },
              ::testing::ThrowsMessage<ProtocolError>(::testing::HasSubstr("identify reply is 20 bytes, the protocol says 64")));
  auto foreign = b;
  foreign[0] = 3;
  EXPECT_THAT([&] { Identity::decode(foreign); }, ::testing::ThrowsMessage<ProtocolError>(::testing::HasSubstr("protocol 3.0")));
}
