#include "ldvrig/conformance/conformance.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>
#include <thread>

#include "ldvrig/base/monotonic_seconds.hpp"
#include "ldvrig/conformance/frame_scan.hpp"
#include "ldvrig/conformance/usb_probe.hpp"
#include "ldvrig/firmware_iface/ldv_device.hpp"
#include "ldvrig/firmware_iface/protocol.hpp"

namespace ldvrig::conformance {

namespace {

using base::monotonic_seconds;
using namespace std::chrono_literals;
namespace fw = firmware_iface;

constexpr std::uint8_t kIn = fw::kRequestTypeIn, kOut = fw::kRequestTypeOut;
constexpr std::uint8_t kIdentify = 0x01, kStart = 0x02, kStop = 0x03, kSetRate = 0x04, kGetStatus = 0x05, kTestPattern = 0x06;
constexpr int kTransfer = 16384;     // the host's transfer in the stream phases: 32 packets
constexpr int kDropTransfer = 65536;  // reading as fast as it can after the device dropped

std::uint32_t u32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | (static_cast<std::uint32_t>(b[at + 1]) << 8) |
         (static_cast<std::uint32_t>(b[at + 2]) << 16) | (static_cast<std::uint32_t>(b[at + 3]) << 24);
}

std::string hex(unsigned v, int digits = 4) {
  char s[16];
  std::snprintf(s, sizeof s, "%0*x", digits, v);
  return s;
}

// A field of NUL-padded ASCII: its text, and whether it is printable and padded with NULs only.
struct AsciiField {
  std::string text;
  bool clean = true;
};
AsciiField ascii_field(const std::vector<std::uint8_t>& b, std::size_t at, std::size_t size) {
  AsciiField f;
  bool ended = false;
  for (std::size_t i = at; i < at + size; ++i) {
    const std::uint8_t c = b[i];
    if (ended) {
      if (c != 0) f.clean = false;
    } else if (c == 0) {
      ended = true;
    } else {
      if (c < 0x20 || c > 0x7E) f.clean = false;
      f.text += static_cast<char>(c);
    }
  }
  return f;
}

// The short packet's timing is judged on 95 % of the transfers, and the rest only against a bound
// five times the page's 10 ms: a device emulated on a loaded host has its USB context late now and
// then, which a real device's timing, its own, is not; a device that waits to fill the host's
// transfers fails both.
constexpr double kUsual = 0.95;
constexpr std::uint32_t kNever = 50000;  // us

// The value below which `fraction` of the sorted values lie (values sorted here).
std::uint32_t at_fraction(std::vector<std::uint32_t>& values, double fraction) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(fraction * static_cast<double>(values.size() - 1))];
}

// The sequence numbers never seen between the frames of a scan.
std::uint64_t gaps_in(const FrameScan& s) {
  std::uint64_t gaps = 0;
  for (std::size_t i = 1; i < s.frames.size(); ++i) gaps += static_cast<std::uint32_t>(s.frames[i].sequence - s.frames[i - 1].sequence - 1);
  return gaps;
}

std::string bound_text(double s) {
  char t[32];
  std::snprintf(t, sizeof t, "%g s", s);
  return t;
}

struct Status {
  std::vector<std::uint8_t> raw;
  std::uint32_t sent = 0, dropped = 0, rate = 0, uptime_ms = 0;
  std::uint16_t flags = 0;
  bool streaming() const { return (flags & 1U) != 0; }
  bool test_pattern() const { return (flags & 2U) != 0; }
};

// The suite could not go on: the device stopped answering as the page says.
class CannotGoOn : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Suite {
 public:
  Suite(libusb_device_handle* handle, const ConformanceOptions& options, const ConformanceProgress& progress)
      : probe_(handle, options.control_timeout), options_(options), progress_(progress) {}

  ConformanceReport run();

 private:
  // The verdicts so far: a rule looked at and what broke it.
  void looked_at(std::string_view id) {
    looked_.emplace(rule(id).id);  // rule(): an id of the table, or it throws
    phase_of_.emplace(std::string(id), phase_);  // the phase that first looked at it
  }
  void fails(std::string_view id, const std::string& what) {
    looked_at(id);
    failures_[std::string(id)].push_back(what);
  }
  void require(std::string_view id, bool ok, const std::string& what) {
    looked_at(id);
    if (!ok) fails(id, what);
  }
  // The suite's progress, and the phase it begins (its time ends where the next begins).
  void step(double fraction, std::string_view phase) {
    end_phase();
    phase_ = phase;
    phase_began_ = monotonic_seconds();
    if (progress_) progress_(fraction, phase);
  }
  void end_phase() {
    if (!phase_.empty()) phase_seconds_.emplace_back(phase_, monotonic_seconds() - phase_began_);
    phase_.clear();
  }

  ControlResult in(std::uint8_t request, std::uint16_t length) { return probe_.control(kIn, request, 0, 0, length); }
  ControlResult out(std::uint8_t request, std::uint16_t value = 0, std::uint16_t index = 0, std::vector<std::uint8_t> data = {}) {
    return probe_.control(kOut, request, value, index, static_cast<std::uint16_t>(data.size()), std::move(data));
  }
  bool set_rate(std::uint32_t hz) { return !out(kSetRate, static_cast<std::uint16_t>(hz & 0xFFFF), static_cast<std::uint16_t>(hz >> 16)).stalled; }
  Status status();
  void stop_and_drain();
  // Reads transfers of `length` for `seconds` (each read bounded by 200 ms) into scan.
  void read_for(double seconds, int length, FrameScan& scan, std::vector<std::size_t>* lengths = nullptr);

  void descriptors();
  void identify();
  void requests();
  void rates();
  void stream();
  void low_rate();
  void test_pattern();
  void drops();
  void frames_everywhere(const FrameScan& scan, const std::vector<std::size_t>& lengths);

  UsbProbe probe_;
  ConformanceOptions options_;
  ConformanceProgress progress_;
  std::set<std::string, std::less<>> looked_;
  std::map<std::string, std::vector<std::string>, std::less<>> failures_;
  std::map<std::string, std::string, std::less<>> not_run_;  // why a rule could not be looked at
  std::map<std::string, std::string, std::less<>> phase_of_;
  std::string phase_;
  double phase_began_ = 0.0;
  std::vector<std::pair<std::string, double>> phase_seconds_;
  std::string serial_;
  std::uint8_t major_ = 0, minor_ = 0;
  std::uint32_t max_rate_ = 0, resolution_ = 0, original_rate_ = 0;
};

Status Suite::status() {
  const ControlResult r = in(kGetStatus, 32);
  if (r.stalled || r.reply.size() != 32) {
    fails("get-status", r.stalled ? "GET_STATUS was answered with a STALL" : "GET_STATUS answered " + std::to_string(r.reply.size()) + " bytes, not 32");
    throw CannotGoOn("GET_STATUS does not answer: nothing else can be judged");
  }
  Status s;
  s.raw = r.reply;
  s.sent = u32(r.reply, 0);
  s.dropped = u32(r.reply, 4);
  s.rate = u32(r.reply, 8);
  s.flags = static_cast<std::uint16_t>(r.reply[12] | (r.reply[13] << 8));
  s.uptime_ms = u32(r.reply, 16);
  return s;
}

void Suite::stop_and_drain() {
  (void)out(kStop);
  const double until = monotonic_seconds() + 3.0;
  while (monotonic_seconds() < until) {
    if (probe_.bulk_read(kDropTransfer, 100ms).bytes.empty()) return;
  }
  throw CannotGoOn("the device still sends frames 3 s after STOP_STREAM");
}

void Suite::read_for(double seconds, int length, FrameScan& scan, std::vector<std::size_t>* lengths) {
  const double until = monotonic_seconds() + seconds;
  while (monotonic_seconds() < until) {
    const Transfer t = probe_.bulk_read(length, 200ms);
    if (t.bytes.empty()) continue;
    scan.add(t.bytes);
    if (lengths) lengths->push_back(t.bytes.size());
  }
}

void Suite::descriptors() {
  const DeviceDescriptor d = probe_.device_descriptor();
  const std::string id = "device-descriptor";
  require(id, d.vendor == fw::kVendorId && d.product == fw::kProductId, "idVendor:idProduct is " + hex(d.vendor) + ":" + hex(d.product));
  require(id, d.bcd_usb == 0x0200, "bcdUSB is 0x" + hex(d.bcd_usb));
  require(id, d.device_class == 0, "bDeviceClass is 0x" + hex(d.device_class, 2));
  require(id, d.max_packet_size0 == 64, "bMaxPacketSize0 is " + std::to_string(d.max_packet_size0));
  require(id, d.manufacturer == 1 && d.product_string == 2 && d.serial_string == 3,
          "the string indices are " + std::to_string(d.manufacturer) + ", " + std::to_string(d.product_string) + ", " + std::to_string(d.serial_string));
  require(id, d.configurations == 1, std::to_string(d.configurations) + " configurations");

  const ConfigurationDescriptor c = probe_.configuration_descriptor();
  const std::string cd = "configuration";
  require(cd, c.value == 1, "bConfigurationValue is " + std::to_string(c.value));
  require(cd, (c.attributes & 0x40U) == 0 && (c.attributes & 0x80U) != 0, "bmAttributes 0x" + hex(c.attributes, 2) + " is not bus powered");
  require(cd, c.max_power == 50, "MaxPower is " + std::to_string(2 * c.max_power) + " mA");
  require(cd, c.interfaces == 1 && c.interface_number == 0 && c.interface_class == 0xFF,
          "interface " + std::to_string(c.interface_number) + " of class 0x" + hex(c.interface_class, 2) + " (of " + std::to_string(c.interfaces) + ")");
  require(cd, c.endpoints == 1 && c.endpoint_address == fw::kStreamEndpoint && (c.endpoint_attributes & 3U) == 2U && c.endpoint_max_packet == 512,
          "endpoint 0x" + hex(c.endpoint_address, 2) + ", attributes 0x" + hex(c.endpoint_attributes, 2) + ", " +
              std::to_string(c.endpoint_max_packet) + " bytes (of " + std::to_string(c.endpoints) + ")");
}

void Suite::identify() {
  const std::string id = "identify";
  const ControlResult r = in(kIdentify, 64);
  if (r.stalled || r.reply.size() != 64) {
    fails(id, r.stalled ? "IDENTIFY was answered with a STALL" : "IDENTIFY answered " + std::to_string(r.reply.size()) + " bytes");
    throw CannotGoOn("IDENTIFY does not answer 64 bytes");
  }
  const std::vector<std::uint8_t>& b = r.reply;
  major_ = b[0];
  minor_ = b[1];
  require(id, major_ == fw::kProtocolMajor, "protocol major " + std::to_string(major_));
  const AsciiField serial = ascii_field(b, 4, 16), firmware = ascii_field(b, 20, 16);
  serial_ = serial.text;
  require(id, !serial.text.empty() && serial.clean, "the serial \"" + serial.text + "\" is empty, not printable or not NUL-padded");
  require(id, firmware.clean, "the firmware version \"" + firmware.text + "\" is not printable or not NUL-padded");
  float wavelength = 0.0f;
  std::memcpy(&wavelength, b.data() + 36, 4);
  require(id, std::isfinite(wavelength) && wavelength > 0.0f, "the wavelength is " + std::to_string(wavelength) + " nm");
  max_rate_ = u32(b, 56);
  resolution_ = u32(b, 60);
  require(id, max_rate_ >= 1, "max_rate_hz is 0");
  require(id, resolution_ >= 1 && resolution_ <= 0xFFFF, "the resolution is " + std::to_string(resolution_) + " mHz per count");
}

void Suite::requests() {
  // The strings, now that IDENTIFY's serial is known.
  const std::string st = "strings";
  const auto languages = probe_.string_descriptor(0, 0);
  require(st, languages && languages->size() >= 4 && (*languages)[1] == 3 && (*languages)[2] == 0x09 && (*languages)[3] == 0x04,
          "string 0 does not offer US English (0x0409)");
  for (std::uint8_t i = 1; i <= 3; ++i) {
    const auto s = probe_.string_descriptor(i, 0x0409);
    require(st, s && s->size() >= 2 && (*s)[1] == 3, "string " + std::to_string(i) + " is not there");
    if (i == 3 && s && s->size() >= 2) {
      std::string text;
      for (std::size_t k = 2; k + 1 < s->size(); k += 2) text += static_cast<char>((*s)[k]);
      require(st, text == serial_, "the serial number string is \"" + text + "\", IDENTIFY's \"" + serial_ + "\"");
    }
  }

  const Status before = status();
  const auto stalled = [&](std::string_view id, ControlResult r, const std::string& what) { require(id, r.stalled, what + " was answered, not stalled"); };
  stalled("unknown-request", in(0x07, 8), "IN request 0x07");
  stalled("unknown-request", out(0x00), "OUT request 0x00");
  stalled("unknown-request", out(0x07), "OUT request 0x07");
  stalled("wrong-direction", probe_.control(kOut, kIdentify, 0, 0, 0), "IDENTIFY host-to-device");
  stalled("wrong-direction", probe_.control(kOut, kGetStatus, 0, 0, 0), "GET_STATUS host-to-device");
  stalled("wrong-direction", probe_.control(kIn, kStart, 0, 0, 8), "START_STREAM device-to-host");
  stalled("wrong-direction", probe_.control(kIn, kSetRate, 100, 0, 8), "SET_RATE device-to-host");
  stalled("wrong-length", in(kIdentify, 63), "IDENTIFY with wLength 63");
  stalled("wrong-length", in(kGetStatus, 31), "GET_STATUS with wLength 31");
  stalled("wrong-length", out(kStart, 0, 0, {0, 0, 0, 0}), "START_STREAM with 4 bytes of data");
  const Status after = status();
  const std::string sc = "stall-changes-nothing";
  require(sc, !after.streaming(), "the device streams");
  require(sc, after.test_pattern() == before.test_pattern(), "the test pattern turned " + std::string(after.test_pattern() ? "on" : "off"));
  require(sc, after.rate == before.rate, "the rate went from " + std::to_string(before.rate) + " to " + std::to_string(after.rate) + " Hz");
  require(sc, after.sent == before.sent, std::to_string(after.sent - before.sent) + " frames were sent");
  if (after.streaming()) stop_and_drain();
}

void Suite::rates() {
  const std::string id = "set-rate-range";
  const auto rate_now = [&] { return status().rate; };
  const std::uint32_t before = rate_now();
  require(id, !set_rate(0), "SET_RATE 0 was taken");
  require(id, rate_now() == before, "after SET_RATE 0 the rate is " + std::to_string(rate_now()) + " Hz");
  require(id, set_rate(1), "SET_RATE 1 was answered with a STALL");
  require(id, rate_now() == 1, "after SET_RATE 1 the rate is " + std::to_string(rate_now()) + " Hz");
  require(id, set_rate(max_rate_), "SET_RATE " + std::to_string(max_rate_) + " (max_rate_hz) was answered with a STALL");
  require(id, rate_now() == max_rate_, "after SET_RATE max_rate_hz the rate is " + std::to_string(rate_now()) + " Hz");
  require(id, !set_rate(max_rate_ + 1), "SET_RATE " + std::to_string(max_rate_ + 1) + " (max_rate_hz + 1) was taken");
  require(id, rate_now() == max_rate_, "after SET_RATE max_rate_hz + 1 the rate is " + std::to_string(rate_now()) + " Hz");
}

// What every frame must be, in any phase: the CRC, the fields, the version, whole frames per transfer.
void Suite::frames_everywhere(const FrameScan& scan, const std::vector<std::size_t>& lengths) {
  std::size_t bad_crc = 0, bad_fields = 0, bad_version = 0;
  for (const ScannedFrame& f : scan.frames) {
    bad_crc += f.crc_ok ? 0 : 1;
    bad_fields += (f.resolution_mhz != resolution_ || f.reserved != 0 || (f.flags & 0xFFC0U) != 0) ? 1 : 0;
    bad_version += (f.major != major_ || f.minor != minor_) ? 1 : 0;
  }
  require("crc", bad_crc == 0, std::to_string(bad_crc) + " of " + std::to_string(scan.frames.size()) + " frames have a wrong CRC");
  require("frame-fields", bad_fields == 0,
          std::to_string(bad_fields) + " frames have another resolution than IDENTIFY's, reserved bytes or flag bits 6-15 set");
  require("versions", bad_version == 0,
          std::to_string(bad_version) + " frames carry another version than IDENTIFY's " + std::to_string(major_) + "." + std::to_string(minor_));
  std::size_t odd = 0;
  for (std::size_t n : lengths) odd += n % 32 == 0 ? 0 : 1;
  std::size_t misplaced = 0;
  for (const ScannedFrame& f : scan.frames) misplaced += (f.offset >= 0 && f.offset % 32 == 0) ? 0 : 1;
  require("whole-frames", odd == 0 && misplaced == 0 && scan.bytes_passed_over == 0,
          std::to_string(odd) + " transfers not a multiple of 32 bytes, " + std::to_string(misplaced) + " frames off a 32-byte boundary, " +
              std::to_string(scan.bytes_passed_over) + " bytes outside frames");
}

void Suite::stream() {
  const std::uint32_t rate = options_.stream_rate_hz;
  (void)out(kTestPattern, 0);
  if (!set_rate(rate)) throw CannotGoOn("SET_RATE " + std::to_string(rate) + " was answered with a STALL while stopped");
  const Status at_start = status();
  const double started = monotonic_seconds();
  (void)out(kStart);
  FrameScan a;
  std::vector<std::size_t> lengths;
  read_for(1.0, kTransfer, a, &lengths);
  const Status streaming = status();
  require("get-status", streaming.streaming(), "GET_STATUS does not say streaming while it streams");
  require("get-status", streaming.rate == rate, "GET_STATUS says " + std::to_string(streaming.rate) + " Hz after SET_RATE " + std::to_string(rate));
  require("get-status", !streaming.test_pattern(), "GET_STATUS says the test pattern is on");
  require("set-rate-while-streaming", !set_rate(rate * 2), "SET_RATE while streaming was taken");
  require("set-rate-while-streaming", status().rate == rate, "the rate changed while streaming");

  // The sequence and the timestamps of the stream as it started.
  const std::string sq = "sequence", ts = "timestamps";
  require(sq, !a.frames.empty(), "no frame came in 1 s at " + std::to_string(rate) + " Hz");
  if (!a.frames.empty()) {
    require(sq, a.frames.front().sequence == 0, "the first frame after START_STREAM has sequence " + std::to_string(a.frames.front().sequence));
    std::size_t jumps = 0, off = 0;
    const double period_us = 1e6 / rate;
    for (std::size_t i = 1; i < a.frames.size(); ++i) {
      jumps += a.frames[i].sequence == a.frames[i - 1].sequence + 1 ? 0 : 1;
      const double step = static_cast<std::uint32_t>(a.frames[i].timestamp_us - a.frames[i - 1].timestamp_us);
      const double expected = period_us * (a.frames[i].sequence - a.frames[i - 1].sequence);
      off += std::abs(step - expected) <= 0.02 * expected + 1.0 ? 0 : 1;
    }
    require(sq, jumps == 0, std::to_string(jumps) + " times the sequence did not go up by 1");
    require(ts, off == 0, std::to_string(off) + " steps of the device time are not the output period within 2 %");
  }
  // The short packet: a transfer ends within 10 ms of its first frame. Its span is taken over each
  // run of consecutive frames in it (frames a device dropped or a restart leave out are no time the
  // transfer was open).
  std::map<std::size_t, std::uint32_t> spans;  // transfer: its longest run of consecutive frames, us
  std::uint32_t run_start = 0;
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    const ScannedFrame& f = a.frames[i];
    if (i == 0 || f.transfer != a.frames[i - 1].transfer || f.sequence != a.frames[i - 1].sequence + 1) run_start = f.timestamp_us;
    spans[f.transfer] = std::max(spans[f.transfer], f.timestamp_us - run_start);
  }
  std::vector<std::uint32_t> sorted;
  for (const auto& [t, span] : spans) sorted.push_back(span);
  const std::uint32_t usual = at_fraction(sorted, kUsual), longest = sorted.empty() ? 0 : sorted.back();
  require("short-packet", usual <= 10000 + 1.02e6 / rate && longest <= kNever,  // a period, and the device clock's drift
          "95 % of the transfers span up to " + std::to_string(usual) + " us of device time at " + std::to_string(rate) +
              " Hz, the longest " + std::to_string(longest) + " us");

  // START while streaming is ignored (the same scan goes on: a frame may straddle the two reads).
  const std::size_t before_second_start = a.frames.size();
  (void)out(kStart);
  std::vector<std::size_t> more;
  read_for(0.3, kTransfer, a, &more);
  const std::string sw = "start-while-streaming";
  require(sw, a.frames.size() > before_second_start, "no frame came after a second START_STREAM");
  if (before_second_start > 0 && a.frames.size() > before_second_start)
    require(sw, a.frames[before_second_start].sequence == a.frames[before_second_start - 1].sequence + 1,
            "after a second START_STREAM the sequence went from " + std::to_string(a.frames[before_second_start - 1].sequence) +
                " to " + std::to_string(a.frames[before_second_start].sequence));

  // STOP: the frames end, and none was made after it.
  const double stopped = monotonic_seconds();
  (void)out(kStop);
  const Status after_stop = status();
  require("stop", !after_stop.streaming(), "GET_STATUS says streaming after STOP_STREAM");
  read_for(0.3, kTransfer, a, &more);
  const std::uint32_t last = a.frames.empty() ? 0 : a.frames.back().sequence;
  const double made_before_stop = (stopped - started) * rate;
  require("stop", last + 1 <= made_before_stop * 1.02 + 0.2 * rate + 2,  // 0.2 s: the host's own lateness in sending STOP
          std::to_string(last + 1) + " frames came of a stream that ran " + std::to_string(stopped - started) + " s at " +
              std::to_string(rate) + " Hz: frames were made after STOP_STREAM");
  const bool quiet = probe_.bulk_read(kTransfer, 200ms).bytes.empty();
  require("stop", quiet, "frames still come 0.3 s after STOP_STREAM");
  if (!quiet) stop_and_drain();

  const Status end = status();
  const std::size_t received = a.frames.size();
  require("get-status", end.sent - at_start.sent >= received,
          "GET_STATUS counts " + std::to_string(end.sent - at_start.sent) + " frames sent, the host received " + std::to_string(received));
  require("get-status", end.uptime_ms > at_start.uptime_ms, "the uptime did not rise");
  bool reserved_zero = true;
  for (std::size_t i = 20; i < 32; ++i) reserved_zero = reserved_zero && end.raw[i] == 0;
  require("get-status", reserved_zero, "GET_STATUS's reserved bytes 20-31 are not 0");

  lengths.insert(lengths.end(), more.begin(), more.end());
  frames_everywhere(a, lengths);
  require("frame-fields", std::all_of(a.frames.begin(), a.frames.end(), [](const ScannedFrame& f) { return (f.flags & 0x20U) == 0; }),
          "a frame carries the test-pattern flag while the pattern is off");
}

void Suite::low_rate() {
  if (!set_rate(10)) throw CannotGoOn("SET_RATE 10 was answered with a STALL while stopped");
  (void)out(kStart);
  FrameScan s;
  std::vector<std::size_t> lengths;
  read_for(0.65, kTransfer, s, &lengths);
  stop_and_drain();
  std::map<std::size_t, std::uint32_t> per_transfer;
  for (const ScannedFrame& f : s.frames) ++per_transfer[f.transfer];
  std::vector<std::uint32_t> counts;
  for (const auto& [t, n] : per_transfer) counts.push_back(n);
  const std::uint32_t usual = at_fraction(counts, kUsual), most = counts.empty() ? 0 : counts.back();
  require("short-packet", s.frames.size() >= 4, std::to_string(s.frames.size()) + " frames came in 0.65 s at 10 Hz");
  require("short-packet", usual <= 1 && most <= 2,
          "at 10 Hz transfers held up to " + std::to_string(usual) + " frames (95 %), the fullest " + std::to_string(most) +
              ": the device waited for more");
  frames_everywhere(s, lengths);
}

void Suite::test_pattern() {
  const std::string id = "test-pattern";
  if (!set_rate(options_.stream_rate_hz)) throw CannotGoOn("SET_RATE was answered with a STALL while stopped");
  require(id, !out(kTestPattern, 1).stalled, "SET_TEST_PATTERN 1 was answered with a STALL");
  require(id, status().test_pattern(), "GET_STATUS does not say the test pattern is on");
  (void)out(kStart);
  FrameScan s;
  std::vector<std::size_t> lengths;
  read_for(0.3, kTransfer, s, &lengths);
  stop_and_drain();
  std::size_t wrong = 0;
  for (const ScannedFrame& f : s.frames)
    wrong += (f.count1 == f.sequence && f.count2 == 0U - f.sequence && (f.flags & 0x20U) != 0) ? 0 : 1;
  require(id, !s.frames.empty(), "no frame came with the test pattern on");
  require(id, wrong == 0, std::to_string(wrong) + " of " + std::to_string(s.frames.size()) + " frames do not carry n, -n and flag bit 5");
  require(id, !out(kTestPattern, 0).stalled, "SET_TEST_PATTERN 0 was answered with a STALL");
  require(id, !status().test_pattern(), "GET_STATUS says the test pattern is on after SET_TEST_PATTERN 0");
  frames_everywhere(s, lengths);
}

void Suite::drops() {
  const std::string id = "drop-counter";
  if (!set_rate(max_rate_)) throw CannotGoOn("SET_RATE max_rate_hz was answered with a STALL while stopped");
  const std::uint32_t before = status().dropped;
  (void)out(kStart);
  const double started = monotonic_seconds();
  bool dropped = false;
  while (!dropped && monotonic_seconds() - started < options_.drop_bound_s) {
    std::this_thread::sleep_for(50ms);  // not reading: the device's buffer fills
    dropped = status().dropped > before;
  }
  // Read again while it streams, until the device has caught up (no drop for 200 ms): every frame
  // it dropped is then followed by one it kept, and shows as a gap.
  FrameScan s;
  std::uint32_t last_count = status().dropped;
  double last_change = monotonic_seconds(), next_look = last_change + 0.1;
  bool caught_up = false;
  const double reading = monotonic_seconds();
  while (!caught_up && monotonic_seconds() - reading < options_.drop_bound_s) {
    const Transfer t = probe_.bulk_read(kDropTransfer, 200ms);
    if (!t.bytes.empty()) s.add(t.bytes);
    if (monotonic_seconds() < next_look) continue;
    next_look = monotonic_seconds() + 0.1;
    const std::uint32_t now_count = status().dropped;
    if (now_count != last_count) {
      last_count = now_count;
      last_change = monotonic_seconds();
    } else {
      caught_up = monotonic_seconds() - last_change >= 0.2;
    }
  }
  (void)out(kStop);
  for (;;) {  // the rest of what was made
    const Transfer t = probe_.bulk_read(kDropTransfer, 200ms);
    if (t.bytes.empty()) break;
    s.add(t.bytes);
  }
  if (!dropped && gaps_in(s) == 0) {
    not_run_[id] = "the device dropped nothing in " + bound_text(options_.drop_bound_s) + " at " + std::to_string(max_rate_) +
                   " Hz with the host not reading (a buffer that large cannot be checked within the bound)";
    return;
  }
  if (!caught_up) {
    not_run_[id] = "the host did not catch up with the device at " + std::to_string(max_rate_) + " Hz within " +
                   bound_text(options_.drop_bound_s) + ": a gap cannot be told from frames the host missed";
    return;
  }
  const std::uint32_t after = status().dropped;
  const std::uint64_t gaps = gaps_in(s);
  require(id, gaps == after - before,
          "the sequence has " + std::to_string(gaps) + " frames missing, GET_STATUS counts " + std::to_string(after - before) + " dropped");
}

ConformanceReport Suite::run() {
  ConformanceReport report;
  const double t0 = monotonic_seconds();
  try {
    step(0.0, "descriptors");
    descriptors();
    identify();
    const Status found = status();
    original_rate_ = found.rate;
    (void)out(kTestPattern, 0);
    stop_and_drain();
    step(0.1, "requests");
    requests();
    rates();
    step(0.2, "stream");
    stream();
    step(0.5, "10 Hz");
    low_rate();
    step(0.65, "test pattern");
    test_pattern();
    step(0.75, "drops");
    drops();
  } catch (const CannotGoOn& e) {
    report.stopped_because = e.what();
  } catch (const fw::UsbError& e) {
    report.stopped_because = e.what();
  }
  // Leave it as found: stopped, no test pattern, its rate.
  try {
    (void)out(kStop);
    (void)out(kTestPattern, 0);
    if (original_rate_ != 0) (void)set_rate(original_rate_);
    while (!probe_.bulk_read(kDropTransfer, 100ms).bytes.empty()) {
    }
  } catch (const fw::UsbError&) {
  }
  end_phase();
  if (progress_) progress_(1.0, "done");
  report.phase_seconds = phase_seconds_;
  for (const Rule& r : rules()) {
    RuleResult result{&r, Verdict::kNotRun, "", ""};
    if (auto p = phase_of_.find(r.id); p != phase_of_.end()) result.phase = p->second;
    if (auto f = failures_.find(r.id); f != failures_.end()) {
      result.verdict = Verdict::kFail;
      for (const std::string& w : f->second) result.detail += (result.detail.empty() ? "" : "; ") + w;
    } else if (looked_.contains(r.id)) {
      result.verdict = Verdict::kPass;
    } else if (auto n = not_run_.find(r.id); n != not_run_.end()) {
      result.detail = n->second;
    } else {
      result.detail = report.stopped_because.empty() ? "not reached" : "not reached: " + report.stopped_because;
    }
    report.results.push_back(std::move(result));
  }
  report.seconds = monotonic_seconds() - t0;
  return report;
}

}  // namespace

bool ConformanceReport::conforms() const {
  return std::all_of(results.begin(), results.end(), [](const RuleResult& r) { return r.verdict == Verdict::kPass; });
}

bool ConformanceReport::any_failed() const {
  return std::any_of(results.begin(), results.end(), [](const RuleResult& r) { return r.verdict == Verdict::kFail; });
}

ConformanceReport run_conformance(libusb_device_handle* handle, const ConformanceOptions& options, const ConformanceProgress& progress) {
  return Suite(handle, options, progress).run();
}

}  // namespace ldvrig::conformance
