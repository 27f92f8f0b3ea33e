// The host driver against the emulated LDV, through the real libusb code path under umockdev.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <set>

#include "ldvrig/firmware_iface/ldv_device.hpp"
#include "ldvrig/nav/velocity_sensors/ldv_model.hpp"
#include "usb_fixture.hpp"

using namespace ldvrig::firmware_iface;
using ldvrig::test::collect;
using ldvrig::test::UsbBench;
using ::testing::HasSubstr;

namespace {

// Every sequence number 0..n-1 exactly once, in order.
void expect_every_sequence_once(const std::vector<TimedFrame>& frames, std::size_t n) {
  ASSERT_EQ(frames.size(), n);
  for (std::size_t i = 0; i < n; ++i)
    if (frames[i].frame.sequence != i) FAIL() << "frame " << i << " has sequence " << frames[i].frame.sequence;
}

}  // namespace

TEST(LdvUsb, EnumeratesAndIdentifies) {
  UsbBench bench;
  const std::vector<LdvListing> ldvs = list_ldvs(bench.usb);
  ASSERT_EQ(ldvs.size(), 1u);
  EXPECT_EQ(ldvs[0].serial, "LDV-SIM-0001");
  EXPECT_EQ(ldvs[0].product, "ldvrig emulated 2D LDV");
  LdvDevice ldv(bench.usb);
  EXPECT_EQ(ldv.identity().serial, "LDV-SIM-0001");
  EXPECT_EQ(ldv.identity().protocol_major, 1);
  EXPECT_FLOAT_EQ(ldv.identity().wavelength_nm, 532.0f);
  EXPECT_FLOAT_EQ(ldv.identity().design_inclination_deg, 70.0f);
  EXPECT_EQ(ldv.identity().frequency_lsb_mhz, 1000u);
  EXPECT_THAT(ldv.describe(), HasSubstr("LDV LDV-SIM-0001 (bus 1 address 2)"));
  EXPECT_FALSE(ldv.status().streaming);
}

TEST(LdvUsb, AnotherSerialIsAClearError) {
  UsbBench bench;
  EXPECT_THAT([&] { LdvDevice ldv(bench.usb, std::string("LDV-0042")); },
              ::testing::ThrowsMessage<UsbError>(HasSubstr("no LDV (USB 1209:0001) with serial LDV-0042; found: LDV-SIM-0001")));
}

TEST(LdvUsb, AnUnknownProtocolVersionIsRefused) {
  UsbBench bench;
  bench.ldv.speak_protocol(2);
  EXPECT_THAT([&] { LdvDevice ldv(bench.usb); },
              ::testing::ThrowsMessage<ProtocolError>(HasSubstr("the LDV speaks protocol 2.0; this ldvrig speaks 1.x")));
}

TEST(LdvUsb, ARateAboveTheIdentitysMaximumIsRefusedBeforeAnythingIsSent) {
  ldvrig::fixtures::LdvDut dut = ldvrig::test::test_dut();
  dut.max_rate_hz = 20000;
  UsbBench bench(dut);
  LdvDevice ldv(bench.usb);
  const std::uint64_t sent = bench.ldv.out_requests();
  EXPECT_THAT([&] { ldv.set_rate(20001); },
              ::testing::ThrowsMessage<UsbError>(HasSubstr("20001 Hz is not a rate this LDV can do: 1 .. 20000 Hz (max_rate_hz")));
  EXPECT_THAT([&] { ldv.set_rate(0); }, ::testing::Throws<UsbError>());
  EXPECT_EQ(bench.ldv.out_requests(), sent);  // the device heard nothing
  ldv.set_rate(20000);
  EXPECT_EQ(bench.ldv.out_requests(), sent + 1);
  EXPECT_EQ(ldv.status().rate_hz, 20000u);
}

// At 10 kHz a transfer carries many frames: one frame of protocol 2 lands inside one, the usual
// protocol follows. The frames before it (in that transfer too) are all kept, the stream ends at
// once, and nothing after it, from that transfer or any other in flight, reaches the reader.
TEST(LdvUsb, AFrameOfAnotherMajorMidTransferKeepsTheFramesBeforeItAndNothingAfter) {
  ldvrig::test::StreamingLdv streaming(10000);
  auto& [bench, ldv, stream] = streaming;
  std::vector<TimedFrame> frames = collect(stream, 5000);
  bench.ldv.send_one_frame_of_protocol(2);
  const std::vector<TimedFrame> rest = collect(stream, 1'000'000, std::chrono::seconds(10));
  frames.insert(frames.end(), rest.begin(), rest.end());
  ASSERT_TRUE(stream.ended());
  ASSERT_TRUE(stream.error());
  EXPECT_THAT(*stream.error(), HasSubstr("protocol 2"));
  expect_every_sequence_once(frames, bench.ldv.protocol_changed_at());
}

class LosslessCapture : public ::testing::TestWithParam<unsigned> {};

TEST_P(LosslessCapture, EverySequenceNumberOnceAndTheSpeedsOfTheModel) {
  const unsigned rate = GetParam();
  UsbBench bench;
  LdvDevice ldv(bench.usb);
  ldv.set_rate(rate);
  LdvStream stream(ldv);
  stream.start();
  const std::size_t n = 2 * rate;  // two seconds
  const std::vector<TimedFrame> frames = collect(stream, n);
  ldv.stop_stream();
  expect_every_sequence_once(frames, n);
  const StreamStats s = stream.stats();
  EXPECT_EQ(s.decoder.crc_errors, 0u);
  EXPECT_EQ(s.decoder.gaps, 0u);
  EXPECT_EQ(s.overflow, 0u);
  // The speeds are the nav model's at 1.5 m/s with the DUT's inclinations (noise 2e-4 m/s).
  const ldvrig::nav::LdvModel truth({0.0, 0.01, -0.005, 0.0});
  const auto expected = truth.probe_speeds(ldvrig::nav::Vec3(0.0, 1.5, 0.0));
  double sum1 = 0, sum2 = 0;
  for (const TimedFrame& f : frames) {
    sum1 += ldvrig::nav::speed_from_doppler(f.frame.doppler1_hz());
    sum2 += ldvrig::nav::speed_from_doppler(f.frame.doppler2_hz());
  }
  EXPECT_NEAR(sum1 / static_cast<double>(n), expected.v1, 1e-4);
  EXPECT_NEAR(sum2 / static_cast<double>(n), expected.v2, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(LdvUsb, LosslessCapture, ::testing::Values(100u, 1000u, 10000u));

TEST(LdvUsb, DeviceTimeMapsOntoHostTimeAcrossTheClockWrap) {
  UsbBench bench;  // the device clock wraps 1 s into the capture and runs 40 ppm fast
  LdvDevice ldv(bench.usb);
  ldv.set_rate(1000);
  LdvStream stream(ldv);
  stream.start();
  const std::vector<TimedFrame> frames = collect(stream, 3000);
  ASSERT_EQ(frames.size(), 3000u);
  double worst = 0.0;
  for (std::size_t i = 1000; i < frames.size(); ++i)  // after the first second's minima
    worst = std::max(worst, std::abs(frames[i].host_time_s - bench.ldv.true_time_of(frames[i].frame.sequence)));
  EXPECT_LT(worst, 0.003);  // a few ms: the latency floor of the emulated link
  EXPECT_GT(frames.back().host_time_s - frames.front().host_time_s, 2.9);
}

// STOP_STREAM lets frames already made still be sent (PROTOCOL.md): a stream stopped with no
// transfer in flight leaves its last frames in the device, and the next stream's transfers bring
// them in before START_STREAM. They are counted as leftovers and dropped: the new stream begins at
// its own frame 0, counts no gap, and stamps its frames where they were made (had the leftovers,
// made a second earlier, been taken, the stamps would run half a second ahead).
TEST(LdvUsb, FramesLeftFromAnEarlierStreamAreDroppedAndTheNextStreamStartsAtItsFrameZero) {
  UsbBench bench;
  LdvDevice ldv(bench.usb);
  ldv.set_rate(1000);
  ldv.start_stream();  // no stream on the host: the frames wait in the device
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ldv.stop_stream();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  LdvStream stream(ldv);
  // Until the leftovers have all come in (none for 300 ms): one that came after START_STREAM would
  // be the new stream's to the host (PROTOCOL.md), and on a busy machine they trickle in.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  auto quiet_since = std::chrono::steady_clock::now();
  for (std::uint64_t seen = 0; std::chrono::steady_clock::now() < deadline;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const std::uint64_t now_seen = stream.stats().leftover;
    if (now_seen != seen || now_seen == 0) {
      seen = now_seen;
      quiet_since = std::chrono::steady_clock::now();
    } else if (std::chrono::steady_clock::now() - quiet_since > std::chrono::milliseconds(300)) {
      break;
    }
  }
  ASSERT_GT(stream.stats().leftover, 0u);
  stream.start();
  const std::vector<TimedFrame> frames = collect(stream, 2000);
  expect_every_sequence_once(frames, 2000);
  const StreamStats s = stream.stats();
  EXPECT_GE(s.leftover, 50u);  // 100 ms at 1 kHz, less what a busy machine's device made late
  EXPECT_EQ(s.decoder.gaps, 0u);
  EXPECT_EQ(s.decoder.missing, 0u);
  EXPECT_GE(s.decoder.frames, frames.size());  // and those that came while the test looked
  double worst = 0.0;
  for (const TimedFrame& f : frames) worst = std::max(worst, std::abs(f.host_time_s - bench.ldv.true_time_of(f.frame.sequence)));
  EXPECT_LT(worst, 0.1);
}

TEST(LdvUsb, TheDeviceClockDriftIsEstimatedOnline) {
  UsbBench bench;  // its crystal runs 40 ppm fast
  LdvDevice ldv(bench.usb);
  ldv.set_rate(1000);
  LdvStream stream(ldv);
  EXPECT_FALSE(stream.stats().drift_ppm);
  stream.start();
  const std::vector<TimedFrame> frames = collect(stream, 60000, std::chrono::seconds(90));  // a minute
  ASSERT_EQ(frames.size(), 60000u);
  ASSERT_TRUE(stream.stats().drift_ppm);
  // Within 8 ppm whatever else the machine does: the line under a minute of per-second minima is
  // not tilted much by the seconds in which the host was late (ClockSync's own tests; beside two
  // CPU hogs, 30 s captures spread over +-4.7 ppm and minute-long ones less; under ASan beside the
  // FAT's test on a slow day, 45.3 ppm: docs/benchmarks.md). A broken estimate is off by tens or
  // hundreds; 8 ppm over a minute is half a millisecond.
  EXPECT_NEAR(*stream.stats().drift_ppm, 40.0, 8.0);
}

TEST(LdvUsb, CorruptedFramesAreCountedAndSkippedWithoutLosingTheirNeighbours) {
  ldvrig::test::StreamingLdv streaming(1000);
  auto& [bench, ldv, stream] = streaming;
  // The window starts at the last frame taken before the corruption, so that a gap right after it shows.
  const std::vector<TimedFrame> before = collect(stream, 100);
  ASSERT_FALSE(before.empty());
  std::vector<TimedFrame> frames{before.back()};
  bench.ldv.corrupt_next_frames(3);
  // On a busy machine the consumer may lag the device by hundreds of frames: take frames until the
  // gap is in the window (at most 5 s of them), then 100 more, its neighbours after it.
  const auto missing_in_window = [&] { return frames.back().frame.sequence - frames.front().frame.sequence + 1 - frames.size(); };
  for (int batch = 0; batch < 50 && missing_in_window() < 3; ++batch) {
    const std::vector<TimedFrame> more = collect(stream, 100);
    frames.insert(frames.end(), more.begin(), more.end());
  }
  const std::vector<TimedFrame> after = collect(stream, 100);
  frames.insert(frames.end(), after.begin(), after.end());
  const StreamStats s = stream.stats();
  EXPECT_EQ(s.decoder.crc_errors, 3u);
  EXPECT_EQ(s.decoder.missing, 3u);
  EXPECT_EQ(s.decoder.gaps, 1u);
  // Every frame around them is there, in order.
  std::set<std::uint32_t> seen;
  for (const TimedFrame& f : frames) seen.insert(f.frame.sequence);
  const std::uint32_t first = frames.front().frame.sequence, last = frames.back().frame.sequence;
  EXPECT_EQ(seen.size(), last - first + 1 - 3);
}

TEST(LdvUsb, DroppedFramesAreReportedAsAGap) {
  ldvrig::test::StreamingLdv streaming(1000);
  auto& [bench, ldv, stream] = streaming;
  collect(stream, 100);
  bench.ldv.drop_next_frames(5);
  collect(stream, 300);
  const StreamStats s = stream.stats();
  EXPECT_EQ(s.decoder.gaps, 1u);
  EXPECT_EQ(s.decoder.missing, 5u);
  EXPECT_EQ(s.decoder.crc_errors, 0u);
}

TEST(LdvUsb, AStalledEndpointIsClearedAndNothingIsLost) {
  ldvrig::test::StreamingLdv streaming(1000);
  auto& [bench, ldv, stream] = streaming;
  const auto before = collect(stream, 200);
  bench.ldv.stall_next_transfer();
  auto after = collect(stream, 800);
  std::vector<TimedFrame> all = before;
  all.insert(all.end(), after.begin(), after.end());
  expect_every_sequence_once(all, 1000);
  EXPECT_EQ(stream.stats().halts, 1u);
  EXPECT_FALSE(stream.error());
}

TEST(LdvUsb, AnUnplugEndsTheStreamWithAClearErrorAndKeepsEveryFrame) {
  ldvrig::test::StreamingLdv streaming(1000);
  auto& [bench, ldv, stream] = streaming;
  auto frames = collect(stream, 500);
  bench.ldv.unplug();
  const auto rest = collect(stream, 100000, std::chrono::seconds(10));
  frames.insert(frames.end(), rest.begin(), rest.end());
  EXPECT_TRUE(stream.ended());
  ASSERT_TRUE(stream.error());
  EXPECT_THAT(*stream.error(), HasSubstr("LDV LDV-SIM-0001 (bus 1 address 2): the LDV was disconnected"));
  expect_every_sequence_once(frames, frames.size());  // what came, came whole and in order
  EXPECT_GE(frames.size(), 500u);
}

TEST(LdvUsb, ASilentDeviceEndsTheStreamWithATimeout) {
  UsbBench bench;
  LdvDevice ldv(bench.usb);
  ldv.set_rate(100);
  StreamConfig config;
  config.transfer_timeout_ms = 200;
  config.silence_timeout_s = 0.5;
  LdvStream stream(ldv, config);
  stream.start();
  collect(stream, 20);
  bench.ldv.go_silent();
  collect(stream, 100000, std::chrono::seconds(10));
  ASSERT_TRUE(stream.error());
  EXPECT_THAT(*stream.error(), HasSubstr("timeout: no data for"));
}

TEST(LdvUsb, TheTestPatternCarriesTheSequence) {
  UsbBench bench;
  LdvDevice ldv(bench.usb);
  ldv.set_test_pattern(true);
  LdvStream stream(ldv);
  stream.start();
  const auto frames = collect(stream, 50);
  ASSERT_EQ(frames.size(), 50u);
  for (const TimedFrame& f : frames) {
    EXPECT_EQ(f.frame.doppler1, static_cast<std::int32_t>(f.frame.sequence));
    EXPECT_EQ(f.frame.doppler2, -static_cast<std::int32_t>(f.frame.sequence));
    EXPECT_TRUE(f.frame.flags & kTestPattern);
  }
  EXPECT_TRUE(ldv.status().test_pattern);
}
