#pragma once
// `ldvrig ldv conformance`: holds an LDV to PROTOCOL.md rule by rule (rules.hpp), from the host's
// side of the cable: descriptors, each vendor request and the STALLs the page asks for, the stream at
// a modest rate, at 10 Hz, with the test pattern, and with the host not reading (the drop counter).
// It sends only requests whose answer the page defines, sets each phase's rate and pattern itself,
// and leaves the device stopped, the test pattern off and its rate as it found it.
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ldvrig/conformance/rules.hpp"

struct libusb_device_handle;

namespace ldvrig::conformance {

enum class Verdict { kPass, kFail, kNotRun };

struct RuleResult {
  const Rule* rule = nullptr;
  Verdict verdict = Verdict::kNotRun;
  std::string detail;  // what was seen: the failures, or why it did not run
  std::string phase;   // the suite's phase that first looked at it ("descriptors", "stream", ...); empty: none did
};

struct ConformanceReport {
  std::vector<RuleResult> results;  // in the order of rules()
  double seconds = 0.0;
  std::vector<std::pair<std::string, double>> phase_seconds;  // each phase of the suite as it ran, and how long
  std::string stopped_because;  // empty, or why the suite could not go on (the device stopped answering)
  bool conforms() const;        // every rule passed
  bool any_failed() const;
};

struct ConformanceOptions {
  std::chrono::milliseconds control_timeout{1000};
  std::uint32_t stream_rate_hz = 1000;  // the main stream phase's rate
  double drop_bound_s = 30.0;           // how long the host waits, not reading, for the device to drop
};

using ConformanceProgress = std::function<void(double fraction, std::string_view phase)>;

ConformanceReport run_conformance(libusb_device_handle* handle, const ConformanceOptions& options = {},
                                  const ConformanceProgress& progress = {});

}  // namespace ldvrig::conformance
