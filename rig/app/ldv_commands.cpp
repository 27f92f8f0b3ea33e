// ldvrig ldv list|info|capture|conformance: the LDV over USB, real or emulated (--sim: an emulated LDV under
// umockdev, in-process; main() re-runs ldvrig under umockdev-wrapper for it).
#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <numbers>
#include <thread>

#include "commands.hpp"
#include "bench_wait_option.hpp"
#include "conformance_output.hpp"
#include "junit_output.hpp"
#include "field_checks.hpp"
#include "finite_checks.hpp"
#include "ldvrig/firmware_iface/ldv_device.hpp"
#include "ldvrig/conformance/conformance.hpp"
#include "ldvrig/fixtures/emulated_ldv.hpp"
#include "ldvrig/rig/bench/station_config.hpp"
#include "ldvrig/rig/procedures/ldv_capture.hpp"
#include "ldvrig/rig/procedures/ldv_identity_json.hpp"
#include "progress_bar.hpp"
#include "simulated_ldv_bench.hpp"

namespace ldvrig::app {

namespace {
namespace fw = firmware_iface;
constexpr double kDeg = std::numbers::pi / 180.0;

struct LdvArgs {
  std::optional<std::string> serial;
  bool sim = false;
  bool json = false;
  double belt_mps = 1.0, tilt_deg = 0.0, rot_deg = 0.0;
  SimulatedDut dut = perfect_dut();
  std::optional<double> unplug_after_s;
};

void add_ldv_options(CLI::App* cmd, LdvArgs& a) {
  cmd->add_option("--serial", a.serial, "The LDV with this serial number (needed when more than one is connected)")->check(kSerialField);
  cmd->add_flag("--sim", a.sim, "Against an emulated LDV (umockdev, in-process) instead of the USB bus");
  cmd->add_flag("--json", a.json, "Print the result as JSON, for machines");
  cmd->add_option("--sim-belt-mps", a.belt_mps, "--sim: belt speed under the emulated LDV")->capture_default_str();
  cmd->add_option("--sim-tilt-deg", a.tilt_deg, "--sim: stage tilt")->capture_default_str();
  cmd->add_option("--sim-rot-deg", a.rot_deg, "--sim: stage rotation")->capture_default_str();
  add_simulated_dut_options(cmd, a.dut);
}

// The emulated LDV of --sim, over a steady bench pose.
std::unique_ptr<EmulatedLdvs> emulated(const LdvArgs& a) {
  if (!a.sim) return nullptr;
  // The fixture's yaw offset adds to the rotation the emulated LDV sees.
  const nav::BenchPose pose{a.belt_mps, a.tilt_deg * kDeg, (a.rot_deg + a.dut.fixture_yaw_deg) * kDeg};
  return std::make_unique<EmulatedLdvs>(a.dut, [pose](double) { return pose; });
}


}  // namespace

void add_ldv_command(CLI::App& app, const GlobalOptions& global) {
  CLI::App* ldv = app.add_subcommand("ldv", "The LDV over USB: list, info, capture, conformance (--sim: an emulated LDV under umockdev)");
  ldv->require_subcommand(1);

  auto la = std::make_shared<LdvArgs>();
  CLI::App* list = ldv->add_subcommand("list", "List the LDVs on the USB buses (VID:PID 1209:0001) with their serial numbers");
  list->add_flag("--sim", la->sim, "Against an emulated LDV");
  list->add_option("--sim-other-ldv", la->dut.other_ldv, "--sim: a second emulated LDV on the bus, of this serial")->check(kSerialField);
  list->add_flag("--json", la->json, "Print the result as JSON");
  list->callback([la] {
    const auto sim = emulated(*la);
    fw::UsbContext usb;
    const std::vector<fw::LdvListing> ldvs = fw::list_ldvs(usb);
    if (la->json) {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& l : ldvs) j.push_back({{"bus", l.bus}, {"address", l.address}, {"serial", l.serial}, {"product", l.product}});
      fmt::print("{}\n", j.dump(2));
      return;
    }
    if (ldvs.empty()) fmt::print("no LDV found (USB {:04x}:{:04x})\n", fw::kVendorId, fw::kProductId);
    for (const auto& l : ldvs) fmt::print("bus {:03d} address {:03d}  serial {}  {}\n", l.bus, l.address, l.serial, l.product);
  });

  auto ia = std::make_shared<LdvArgs>();
  CLI::App* info = ldv->add_subcommand("info", "Identify an LDV: serial, firmware, wavelength, design inclination, its factory\n"
                                               "calibration, and its status and counters");
  add_ldv_options(info, *ia);
  info->callback([ia] {
    const auto sim = emulated(*ia);
    fw::UsbContext usb;
    fw::LdvDevice dev(usb, ia->serial);
    const fw::Identity& id = dev.identity();
    const fw::DeviceStatus s = dev.status();
    nlohmann::json j = rig::identity_json(id);
    j["status"] = {{"streaming", s.streaming}, {"rate_hz", s.rate_hz}, {"frames_sent", s.frames_sent},
                   {"frames_dropped", s.frames_dropped}, {"temperature_c", s.temperature_c}, {"uptime_ms", s.uptime_ms}};
    if (ia->json) {
      fmt::print("{}\n", j.dump(2));
      return;
    }
    fmt::print("{}\n", dev.describe());
    for (const auto& [k, v] : j.items())
      if (k != "status") fmt::print("  {:<24} {}\n", k, v.dump());
    for (const auto& [k, v] : j["status"].items()) fmt::print("  status.{:<17} {}\n", k, v.dump());
  });

  auto ka = std::make_shared<LdvArgs>();
  CLI::App* conform = ldv->add_subcommand(
      "conformance",
      "Hold an LDV to PROTOCOL.md rule by rule (docs/firmware.md, \"Conformance\"): descriptors, each vendor\n"
      "request and its STALLs, the stream at 1 kHz and 10 Hz, the test pattern, the drop counter with the\n"
      "host not reading. A table and a verdict; exit 0 when it conforms, 1 naming each rule it breaks, 2 when\n"
      "a rule could not be run. It sends only requests the page defines, and leaves the LDV stopped, the test\n"
      "pattern off and its rate as it was. 4.5 s against the emulated LDV (the drop check waits, up to\n"
      "--drop-bound-s, for the device's buffer to fill at its highest rate)");
  add_ldv_options(conform, *ka);
  auto drop_bound = std::make_shared<double>(30.0);
  conform->add_option("--drop-bound-s", *drop_bound, "How long to wait, not reading, for the device to drop frames")
      ->check(kFinitePositive)
      ->capture_default_str();
  std::vector<std::string> mutants(fixtures::ldv_mutant_names().begin(), fixtures::ldv_mutant_names().end());
  conform
      ->add_option("--sim-mutant", ka->dut.mutant, "--sim: an emulated LDV that breaks this rule of the page (a rule's id, as the table names it)")
      ->check(CLI::IsMember(mutants))
      ->needs(conform->get_option("--sim"));
  auto junit = std::make_shared<std::optional<std::filesystem::path>>();
  add_junit_option(conform, *junit);
  auto station_file = std::make_shared<std::optional<std::filesystem::path>>();
  auto wait_s = std::make_shared<std::optional<double>>();
  conform
      ->add_option("--station", *station_file, "The station whose bench holds the LDV: its bench is taken for the suite (so that no FAT\n"
                                               "uses the LDV meanwhile; nothing on the bench moves), waiting with --wait-for-bench")
      ->check(CLI::ExistingFile);
  add_wait_for_bench_option(conform, *wait_s);
  conform->get_option("--wait-for-bench")->needs(conform->get_option("--station"));
  conform->callback([ka, drop_bound, junit, station_file, wait_s, &global] {
    ka->dut.fifo_frames = 1U << 14;  // --sim: a buffer of 512 KiB, as a real LDV might have: full in 0.3 s at 50 kHz
    const auto sim = emulated(*ka);
    fw::UsbContext usb;
    std::optional<fw::LdvDevice> opened;
    std::unique_ptr<rig::BenchLock> bench;  // the station's, held until the suite has left the LDV as it found it
    std::string host = "localhost";
    with_junit_of_errors(*junit, "ldv conformance " + ka->serial.value_or("(no LDV opened)"), "conformance", host, [&] {
      if (*station_file) {
        const rig::StationConfig station = rig::StationConfig::load(**station_file);
        host = station.id;
        std::vector<rig::LinkConfig> links;
        for (const rig::DeviceConfig* d : station.devices()) links.push_back(d->link);
        bench = std::make_unique<rig::BenchLock>(links, station.lock_dir, rig::this_command_line(), bench_wait_of(*wait_s));
      }
      opened.emplace(usb, ka->serial);
    });
    fw::LdvDevice& dev = *opened;
    conformance::ConformanceOptions options;
    options.drop_bound_s = *drop_bound;
    rig::ProgressBar bar("conformance " + dev.identity().serial, !global.quiet && !ka->json);
    const conformance::ConformanceReport r =
        conformance::run_conformance(dev.handle(), options, [&](double f, std::string_view phase) { bar.update(f, std::string(phase)); });
    bar.finish();
    if (ka->json) {
      fmt::print("{}\n", conformance_json(r, dev.describe()).dump(2));
    } else {
      fmt::print("{}", conformance_table(r, dev.describe()));
    }
    if (*junit) write_junit_of_conformance(**junit, r, dev.describe(), host);
    if (const int code = conformance_exit_code(r); code != 0) throw ProcedureOutcome{code};
  });

  auto ca = std::make_shared<LdvArgs>();
  auto request = std::make_shared<rig::CaptureRequest>();
  CLI::App* capture = ldv->add_subcommand(
      "capture", "Capture --seconds of frames at --rate-hz into --out (the drive format's ldv.csv: t on the host's\n"
                 "monotonic clock, v1, v2 in m/s, valid; then quality1, quality2, flags, sequence). A live line shows\n"
                 "rate, frames, CRC errors and gaps; the summary (and --json) counts what the protocol counts: bytes passed\n"
                 "over, CRC errors, gaps and missing frames, the host queue's overflow, endpoint halts, and the frames the\n"
                 "device itself dropped (its GET_STATUS counter, read before and after). t strictly increases. A rate above\n"
                 "the LDV's max_rate_hz is refused before anything is sent. A capture that ends early (unplug, timeout,\n"
                 "another protocol) keeps what it got and exits 2.");
  add_ldv_options(capture, *ca);
  capture->add_option("--seconds", request->seconds, "Duration")->required()->check(kFinitePositive);
  capture->add_option("--rate-hz", request->rate_hz, "Output rate of the LDV")->required()->check(CLI::Range(1, 50000));
  capture->add_option("--out", request->out, "Output file (CSV)")->required();
  capture->add_option("--sim-unplug-after-s", ca->unplug_after_s, "--sim: unplug the emulated LDV this long into the capture");
  capture->callback([ca, request, &global] {
    const auto sim = emulated(*ca);
    fw::UsbContext usb;
    fw::LdvDevice dev(usb, ca->serial);
    std::atomic<bool> done{false};
    std::thread unplugger;
    if (sim && ca->unplug_after_s) {
      unplugger = std::thread([&] {
        const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(*ca->unplug_after_s);
        while (!done && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        if (!done) sim->dut().unplug();
      });
    }
    struct Join {
      std::atomic<bool>& done;
      std::thread& t;
      ~Join() {
        done = true;
        if (t.joinable()) t.join();
      }
    } join{done, unplugger};
    rig::ProgressBar bar("capture " + dev.identity().serial, !global.quiet);
    const rig::CaptureResult r =
        rig::capture_ldv(dev, *request, [&](double fraction, const std::string& figures) { bar.update(fraction, figures); });
    if (!r.error) bar.finish();
    if (ca->json) {
      fmt::print("{}\n", r.json(request->out).dump(2));
    } else {
      fmt::print("{}: {}\n", request->out.string(), r.summary());
    }
    if (r.error) throw std::runtime_error(*r.error + "; the " + std::to_string(r.frames) + " frames received are in " + request->out.string());
  });
}

}  // namespace ldvrig::app
