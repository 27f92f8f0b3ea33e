// Speed of the LDV's USB side (docs/benchmarks.md): the frame decoder alone; the host's CPU time
// per second of a 10 kHz stream through the emulated LDV; and the largest frame rate the host
// captures from the emulator without loss. Run under umockdev's preload:
//     umockdev-wrapper build/release/tests/benchmarks/usb_benchmarks
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <unistd.h>

#include "ldvrig/firmware_iface/frame_codec.hpp"
#include "ldvrig/firmware_iface/ldv_stream.hpp"
#include "ldvrig/fixtures/emulated_ldv.hpp"

using namespace ldvrig;
namespace fw = firmware_iface;

namespace {

std::vector<std::uint8_t> frames(std::size_t n) {
  std::vector<std::uint8_t> s;
  for (std::uint32_t i = 0; i < n; ++i) {
    fw::Frame f;
    f.sequence = i;
    f.device_time_us = 100 * i;
    f.doppler1 = 3'000'000 + static_cast<std::int32_t>(i % 1000);
    f.doppler2 = 2'900'000;
    const auto b = fw::encode_frame(f);
    s.insert(s.end(), b.begin(), b.end());
  }
  return s;
}

void BM_DecodeFrames(benchmark::State& state) {
  const std::vector<std::uint8_t> stream = frames(512);  // one 16 KiB transfer
  std::vector<fw::Frame> out;
  out.reserve(512);
  fw::FrameDecoder decoder;
  for (auto _ : state) {
    out.clear();
    decoder.feed(stream, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * 512);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(stream.size()));
}
BENCHMARK(BM_DecodeFrames);

// CPU seconds of the host's threads: the stream's event thread and the consumer (the main
// thread); not the emulator's, nor umockdev's (from /proc).
double host_cpu() {
  double ticks = 0;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::string name;
    std::getline(std::ifstream(task.path() / "comm"), name);
    if (name != "ldv-events" && task.path().filename() != std::to_string(getpid())) continue;
    std::string stat;
    std::getline(std::ifstream(task.path() / "stat"), stat);
    std::istringstream fields(stat.substr(stat.rfind(')') + 2));
    std::string skip;
    for (int i = 0; i < 11; ++i) fields >> skip;  // fields 3..13
    double utime = 0, stime = 0;
    fields >> utime >> stime;
    ticks += utime + stime;
  }
  return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double process_cpu() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

struct StreamRun {
  std::uint64_t received = 0, lost = 0;
  double seconds = 0, host_cpu = 0, process_cpu = 0;
};

// Streams `seconds` at `rate` from a fresh emulated LDV, consuming as fast as it can.
StreamRun stream_for(std::uint32_t rate, double seconds) {
  fixtures::LdvDut dut;
  dut.max_rate_hz = 2'000'000;
  fixtures::EmulatedLdv ldv(dut, [](double) { return nav::BenchPose{1.5, 0.0, 0.0}; });
  fw::UsbContext usb;
  fw::LdvDevice device(usb);
  device.set_rate(rate);
  fw::StreamConfig config;
  config.transfer_bytes = 65536;
  fw::LdvStream stream(device, config);
  const std::uint64_t expected = static_cast<std::uint64_t>(rate * seconds);
  const double cpu0 = process_cpu(), host0 = host_cpu();
  const auto t0 = std::chrono::steady_clock::now();
  device.start_stream();
  StreamRun run;
  fw::TimedFrame f;
  while (run.received < expected && !stream.ended() &&
         std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(seconds + 5.0)) {
    if (stream.pop(f)) {
      ++run.received;
    } else {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.process_cpu = process_cpu() - cpu0;
  run.host_cpu = host_cpu() - host0;
  const fw::StreamStats s = stream.stats();
  run.lost = s.decoder.missing + s.overflow + (expected - run.received);
  device.stop_stream();
  return run;
}

void BM_HostCpuOf10kHzStream(benchmark::State& state) {
  for (auto _ : state) {
    const StreamRun r = stream_for(10000, 5.0);
    state.SetIterationTime(r.seconds);
    state.counters["host_cpu_s_per_s"] = r.host_cpu / r.seconds;
    state.counters["process_cpu_s_per_s"] = r.process_cpu / r.seconds;  // host + emulator + umockdev
    state.counters["lost"] = static_cast<double>(r.lost);
  }
}
BENCHMARK(BM_HostCpuOf10kHzStream)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

void BM_LosslessRate(benchmark::State& state) {
  for (auto _ : state) {
    const StreamRun r = stream_for(static_cast<std::uint32_t>(state.range(0)), 3.0);
    state.SetIterationTime(r.seconds);
    state.counters["lost"] = static_cast<double>(r.lost);
    state.counters["received"] = static_cast<double>(r.received);
    state.counters["achieved_hz"] = static_cast<double>(r.received) / r.seconds;
  }
}
BENCHMARK(BM_LosslessRate)->Arg(100000)->Arg(200000)->Arg(400000)->Arg(600000)->Arg(800000)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace
