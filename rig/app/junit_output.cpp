#include "junit_output.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "commands.hpp"
#include "ldvrig/rig/bench/interrupt.hpp"
#include "ldvrig/rig/files/json_file.hpp"
#include "ldvrig/rig/records/junit_of_record.hpp"

namespace ldvrig::app {

namespace {

using rig::JUnitCase;

std::string with_underscores(std::string s) {
  std::replace(s.begin(), s.end(), ' ', '_');
  return s;
}

}  // namespace

void add_junit_option(CLI::App* cmd, std::optional<std::filesystem::path>& junit) {
  cmd->add_option("--junit", junit, "Also write the verdict as JUnit XML for a CI server (GitLab, Jenkins; docs/ci.md): a testcase per\n"
                                    "measurement or check; written whatever the outcome");
}

void write_junit_of_run(const std::filesystem::path& file, const rig::ProcedureResult& r) {
  nlohmann::json record;
  try {
    record = rig::read_json_file(r.record);
  } catch (const std::exception& e) {  // the record could not be written: the run is an ERROR, and the report says why
    rig::write_junit(file, rig::junit_of_error("run " + r.run_id, "", "run", "ERROR",
                                               fmt::format("{} ({}); its record cannot be read: {}", to_string(r.outcome), r.why, e.what())));
    return;
  }
  rig::write_junit(file, rig::junit_of_record(record, {r.record, r.report, r.calibration}));
}

void write_junit_of_station_check(const std::filesystem::path& file, const rig::StationConfig& config,
                                  const std::vector<rig::StationFinding>& findings, double seconds) {
  rig::JUnitSuite s;
  s.name = "station check " + config.id;
  s.timestamp = rig::junit_timestamp_now();
  s.hostname = config.id;
  s.time_s = seconds;
  s.properties = {{"station_file", config.file.string()}, {"simulated", config.simulated ? "true" : "false"}};
  bool usable = true;
  for (const rig::StationFinding& f : findings) {
    JUnitCase c{"station_check." + with_underscores(f.device), f.check, 0.0, JUnitCase::Result::kPass, "", "", ""};
    if (f.verdict == rig::StationFinding::Verdict::kFail) {
      c.result = JUnitCase::Result::kFailure;
      c.type = "FAIL";
      c.message = f.detail;
      usable = false;
    } else if (f.verdict == rig::StationFinding::Verdict::kWarn) {
      s.system_out.push_back(fmt::format("WARN: {} {}: {}", f.device, f.check, f.detail));
    }
    s.cases.push_back(c);
  }
  s.system_out.insert(s.system_out.begin(), usable ? "verdict: the station is usable" : "verdict: NOT usable");
  rig::write_junit(file, s);
}

void write_junit_of_conformance(const std::filesystem::path& file, const conformance::ConformanceReport& r, const std::string& device,
                                const std::string& hostname) {
  rig::JUnitSuite s;
  s.name = "ldv conformance " + device;
  s.timestamp = rig::junit_timestamp_now();
  s.hostname = hostname;
  s.time_s = r.seconds;
  s.properties = {{"device", device}, {"protocol", "firmware_iface/PROTOCOL.md 1.0"}};
  const auto seconds_of = [&](const std::string& phase) {
    for (const auto& [name, seconds] : r.phase_seconds)
      if (name == phase) return seconds;
    return 0.0;
  };
  for (const conformance::RuleResult& x : r.results) {
    JUnitCase c{x.phase.empty() ? "conformance" : "conformance." + with_underscores(x.phase), std::string(x.rule->id), seconds_of(x.phase),
                JUnitCase::Result::kPass, "", "", ""};
    const std::string rule = fmt::format("PROTOCOL.md section {}: {}", x.rule->section, x.rule->statement);
    if (x.verdict == conformance::Verdict::kFail) {
      c.result = JUnitCase::Result::kFailure;
      c.type = "FAIL";
      c.message = x.detail;
      c.detail = rule;
    } else if (x.verdict == conformance::Verdict::kNotRun) {
      c.result = JUnitCase::Result::kSkipped;
      c.message = x.detail;
    }
    s.cases.push_back(c);
  }
  if (!r.stopped_because.empty())
    s.cases.push_back({"conformance", "suite", r.seconds, JUnitCase::Result::kError, "ERROR", "the suite stopped: " + r.stopped_because, ""});
  s.system_out.push_back(r.conforms() ? device + ": conforms to PROTOCOL.md 1.0" : device + ": does not conform to PROTOCOL.md 1.0");
  rig::write_junit(file, s);
}

void with_junit_of_errors(const std::optional<std::filesystem::path>& file, const std::string& suite_name, const std::string& classname,
                          const std::string& hostname, const std::function<void()>& work) {
  try {
    work();
  } catch (const ProcedureOutcome&) {
    throw;
  } catch (const std::exception& e) {
    if (file) {
      const bool aborted = dynamic_cast<const rig::Aborted*>(&e) != nullptr;
      try {
        rig::write_junit(*file, rig::junit_of_error(suite_name, hostname, classname, aborted ? "ABORTED" : "ERROR", e.what()));
      } catch (const std::exception& written) {  // the work's own error is the one to report
        fmt::print(stderr, "ldvrig: warning: {}\n", written.what());
      }
    }
    throw;
  }
}

}  // namespace ldvrig::app
