#include "ldvrig/rig/records/junit_of_record.hpp"

#include <ctime>

#include <fmt/format.h>

namespace ldvrig::rig {

namespace {

using nlohmann::json;
using Result = JUnitCase::Result;

std::string text_of(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// Seconds between two of the record's UTC times ("2026-12-23T19:12:50Z"); 0 where either is missing.
double seconds_between(const std::string& from, const std::string& to) {
  const auto parse = [](const std::string& s, std::time_t& t) {
    std::tm tm{};
    const char* end = strptime(s.c_str(), "%Y-%m-%dT%H:%M:%S", &tm);
    if (end == nullptr) return false;
    t = timegm(&tm);
    return true;
  };
  std::time_t a = 0, b = 0;
  return parse(from, a) && parse(to, b) && b > a ? static_cast<double>(b - a) : 0.0;
}

// A phase's or the run's time: its duration_s, else from its started and ended (whole seconds:
// records before duration_s was kept).
double time_of(const json& j) {
  const auto it = j.find("duration_s");
  if (it != j.end() && it->is_number()) return it->get<double>();
  return seconds_between(text_of(j, "started"), text_of(j, "ended"));
}

std::string number(const json& j) { return j.is_number() ? fmt::format("{:.6g}", j.get<double>()) : "-"; }

// "[-1, 1] deg", "[-, 0.05] m/s" (an open side as "-").
std::string limits_of(const json& m) {
  return fmt::format("[{}, {}] {}", number(m.value("low", json())), number(m.value("high", json())), text_of(m, "unit"));
}

JUnitCase measurement_case(const json& m, const std::string& classname, double time_s) {
  JUnitCase c{classname, text_of(m, "name"), time_s, Result::kPass, "", "", ""};
  const std::string outcome = text_of(m, "outcome");
  const std::string value = number(m.value("value", json()));
  if (outcome == "FAIL") {
    c.result = Result::kFailure;
    c.type = "FAIL";
    c.message = fmt::format("{} = {} {}, outside its limits {}", c.name, value, text_of(m, "unit"), limits_of(m));
  } else if (outcome == "UNSET" || (outcome != "PASS" && outcome != "MARGINAL" && outcome != "SKIPPED")) {
    c.result = Result::kFailure;  // UNSET counts as FAIL; so does an outcome this version does not know
    c.type = outcome.empty() ? "UNSET" : outcome;
    c.message = fmt::format("{} was never measured (limits {}): UNSET, which fails the run", c.name, limits_of(m));
  } else if (outcome == "SKIPPED") {
    c.result = Result::kSkipped;
    c.message = fmt::format("{} was skipped", c.name);
  }
  return c;
}

// The error of a phase that ended in one: of the run's type where that ended the run (ABORTED, TIMEOUT).
JUnitCase phase_error_case(const json& phase, const std::string& classname, double time_s, const std::string& run_outcome, bool last) {
  const std::string type = last && (run_outcome == "ABORTED" || run_outcome == "TIMEOUT") ? run_outcome : "ERROR";
  const std::string error = text_of(phase, "error");
  return {classname, text_of(phase, "name"), time_s, Result::kError, type, error.empty() ? "the phase ended in an error" : error, ""};
}

// failed: the testcases that did not pass ("bench_fit dtheta1_deg").
JUnitCase verdict_case(const json& record, const std::string& kind, const std::vector<std::string>& failed) {
  JUnitCase c{kind, "outcome", time_of(record), Result::kPass, "", "", ""};
  const std::string outcome = text_of(record, "outcome");
  const std::string why = text_of(record, "ended_because");
  if (outcome == "PASS") return c;
  if (outcome == "FAIL") {
    c.result = Result::kFailure;
    c.type = "FAIL";
    std::string names;
    for (const std::string& f : failed) names += (names.empty() ? "" : ", ") + f;
    c.message = why.empty() ? fmt::format("FAIL: {}", names.empty() ? "a phase failed" : names) : why;
    return c;
  }
  c.result = Result::kError;
  c.type = outcome.empty() ? "ERROR" : outcome;
  c.message = outcome.empty() ? "the run did not finish: its record has no outcome (the program was ended)"
                              : (why.empty() ? "the run ended " + outcome : why);
  return c;
}

}  // namespace

JUnitSuite junit_of_record(const json& record, const std::vector<std::filesystem::path>& files) {
  JUnitSuite s;
  const std::string kind = text_of(record, "kind");
  const json dut = record.value("dut", json::object());
  const std::string serial = dut.is_object() ? text_of(dut, "serial") : "";
  const json station = record.value("station", json::object());
  s.name = kind + " " + serial;
  const std::string started = text_of(record, "started");
  s.timestamp = started.ends_with('Z') ? started.substr(0, started.size() - 1) : started;
  s.hostname = station.is_object() ? text_of(station, "id") : "";
  s.time_s = time_of(record);
  s.properties = {{"run_id", text_of(record, "id")}, {"procedure", kind}, {"dut_serial", serial}, {"operator", text_of(record, "operator")},
                  {"outcome", text_of(record, "outcome")}};
  if (record.contains("attempt") && record["attempt"].is_number_integer())
    s.properties.emplace_back("attempt", std::to_string(record["attempt"].get<long long>()));
  const json software = record.value("software", json::object());
  if (software.is_object())
    s.properties.emplace_back("software", text_of(software, "version") + " (" + text_of(software, "commit") +
                                              (software.value("dirty", false) ? ", dirty" : "") + ")");
  for (const char* file : {"plan", "limits"}) {
    const json f = record.value(file, json());
    if (f.is_object()) s.properties.emplace_back(file, text_of(f, "name") + " " + text_of(f, "version") + " (sha256 " + text_of(f, "sha256") + ")");
  }
  s.properties.emplace_back("simulated", record.value("simulated", false) ? "true" : "false");

  std::vector<std::string> marginal;
  const json phases = record.value("phases", json::array());
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const json& phase = phases[i];
    const std::string name = text_of(phase, "name");
    const std::string classname = kind + "." + name;
    const std::string outcome = text_of(phase, "outcome");
    const double time_s = time_of(phase);
    const json ms = phase.value("measurements", json::array());
    const bool last = i + 1 == phases.size();
    for (const json& m : ms) {
      s.cases.push_back(measurement_case(m, classname, time_s));
      if (text_of(m, "outcome") == "MARGINAL")
        marginal.push_back(fmt::format("MARGINAL: {} = {} {}, inside its limits {} but outside its marginal band", text_of(m, "name"),
                                       number(m.value("value", json())), text_of(m, "unit"), limits_of(m)));
    }
    if (outcome == "ERROR") {
      s.cases.push_back(phase_error_case(phase, classname, time_s, text_of(record, "outcome"), last));
    } else if (ms.empty()) {
      JUnitCase c{classname, name, time_s, Result::kPass, "", "", ""};
      if (outcome == "SKIP") {
        c.result = Result::kSkipped;
        c.message = text_of(phase, "error");
      } else if (outcome == "FAIL") {
        c.result = Result::kFailure;
        c.type = "FAIL";
        c.message = text_of(phase, "error").empty() ? "the phase failed" : text_of(phase, "error");
      }
      s.cases.push_back(c);
    }
  }
  std::vector<std::string> failed;
  for (const JUnitCase& c : s.cases)
    if (c.result == Result::kFailure || c.result == Result::kError) failed.push_back(c.classname.substr(kind.size() + 1) + " " + c.name);
  s.cases.push_back(verdict_case(record, kind, failed));

  const std::string outcome = text_of(record, "outcome");
  const std::string why = text_of(record, "ended_because");
  s.system_out.push_back(fmt::format("{} {}: {}{}", kind, serial, outcome.empty() ? "unfinished" : outcome, why.empty() ? "" : " (" + why + ")"));
  s.system_out.push_back("run: " + text_of(record, "id"));
  for (const std::filesystem::path& f : files) {
    if (!std::filesystem::exists(f)) continue;
    s.system_out.push_back(f.filename().stem().string() + ": " + f.string());
    s.attachments.push_back(f);
  }
  s.system_out.insert(s.system_out.end(), marginal.begin(), marginal.end());
  return s;
}

}  // namespace ldvrig::rig
