#pragma once
// --junit FILE: what fat, checkout, station check and ldv conformance (and the station server's
// runs) leave for a CI server, as JUnit XML (rig/records/junit_report.hpp; docs/ci.md). The file
// is written whatever the verdict, and also where the work ended before it could judge anything
// (one error testcase that says why), so that a pipeline never finds no report.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "ldvrig/conformance/conformance.hpp"
#include "ldvrig/rig/bench/station_check.hpp"
#include "ldvrig/rig/bench/station_config.hpp"
#include "ldvrig/rig/procedures/procedures.hpp"

namespace ldvrig::app {

void add_junit_option(CLI::App* cmd, std::optional<std::filesystem::path>& junit);

// A FAT's or a checkout's run, from its record, with its record, report and calibration attached.
void write_junit_of_run(const std::filesystem::path& file, const rig::ProcedureResult& r);
// Every check of `station check` a testcase (classname "station_check.DEVICE"); a WARN passes and is
// listed in the suite's output.
void write_junit_of_station_check(const std::filesystem::path& file, const rig::StationConfig& config,
                                  const std::vector<rig::StationFinding>& findings, double seconds);
// Every rule a testcase (classname "conformance.PHASE", the phase's time); a rule not run is
// skipped with why, and a suite that could not go on is an error.
// hostname: the station's id where the suite ran on a station's bench, else "localhost".
void write_junit_of_conformance(const std::filesystem::path& file, const conformance::ConformanceReport& r, const std::string& device,
                                const std::string& hostname);

// Runs work; where it throws (anything but a verdict's ProcedureOutcome), writes a JUnit file of one
// error (type ABORTED for Ctrl-C or SIGTERM, else ERROR) with the message, then rethrows. hostname
// is read when the error is written: work may set it (the station's id) once it knows it.
void with_junit_of_errors(const std::optional<std::filesystem::path>& file, const std::string& suite_name, const std::string& classname,
                          const std::string& hostname, const std::function<void()>& work);

}  // namespace ldvrig::app
