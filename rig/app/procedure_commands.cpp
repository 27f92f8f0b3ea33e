// ldvrig fat and ldvrig checkout: the bench procedures, against a station and a real LDV, or with
// --sim against the whole simulated bench (stage and belt over Modbus TCP on loopback, the LDV
// emulated under umockdev: main() re-runs ldvrig under umockdev-wrapper for it).
#include <fmt/format.h>

#include <cstdlib>
#include <optional>

#include "commands.hpp"
#include "field_checks.hpp"
#include "finite_checks.hpp"
#include "bench_wait_option.hpp"
#include "junit_output.hpp"
#include "ldvrig/base/data_dir.hpp"
#include "procedure_runner.hpp"
#include "progress_bar.hpp"
#include "simulated_ldv_bench.hpp"

namespace ldvrig::app {

namespace {

namespace fw = firmware_iface;
const std::filesystem::path kFixtures = base::data_dir(LDVRIG_FIXTURES_DIR);  // installed, or the source tree's

struct ProcedureArgs {
  std::optional<std::filesystem::path> station;
  bool sim = false;
  std::optional<std::string> serial;
  std::filesystem::path plan, limits = kFixtures / "limits" / "fat-limits.toml", out;
  std::optional<std::string> db, shared_db;  // default: the station's [results], else default_results_db()
  bool sync_simulated = false;  // --include-simulated: a simulated bench's run is synced too
  std::optional<std::string> operator_name;  // required on a real bench, unless the station's policy is "login"
  std::optional<std::filesystem::path> calib, sim_config;
  std::optional<std::string> accept_calibration_of, accept_reason;
  std::optional<double> time_limit_s;
  bool allow_expired_station = false;
  std::optional<std::filesystem::path> junit;
  std::optional<double> wait_for_bench_s;
  SimulatedDut dut;
};

void add_procedure_options(CLI::App* cmd, ProcedureArgs& a) {
  auto* st = cmd->add_option("--station", a.station, "Station configuration (TOML)")->check(CLI::ExistingFile);
  auto* sim = cmd->add_flag("--sim", a.sim, "On the simulated bench: stage and belt over Modbus TCP on loopback, an emulated LDV");
  st->excludes(sim);
  cmd->add_option("--serial", a.serial, "The LDV with this serial number (needed when more than one is connected)")->check(kSerialField);
  cmd->add_option("--plan", a.plan, "Bench plan (TOML)")->check(CLI::ExistingFile)->capture_default_str();
  cmd->add_option("--limits", a.limits, "Limits file (TOML)")->check(CLI::ExistingFile)->capture_default_str();
  cmd->add_option("--out", a.out, "Folder for the record, the raw captures and the report")->required();
  cmd->add_option("--db", a.db, "Results database: a SQLite file or a PostgreSQL URI (default: the station's [results] db,\n"
                                "else " + default_results_db().string() + ")");
  cmd->add_option("--shared-db", a.shared_db, "The factory's shared results database (PostgreSQL), which the run is synced to once\n"
                                              "it has ended (default: the station's [results] shared); the run is kept locally\n"
                                              "whether or not that succeeds");
  cmd->add_flag("--include-simulated", a.sync_simulated, "Sync the run to the shared database also when the bench is simulated (--sim, a\n"
                                                        "station with simulated = true), whose runs are left out by default");
  cmd->add_option("--operator", a.operator_name, "Who runs the test: the record is signed with it. Required on a real bench unless the\n"
                                                "station's [station] operator_policy is \"login\" (the login name); with --sim the login name,\n"
                                                "else \"simulation\"")
      ->check(kOperatorName);
  cmd->add_option("--time-limit-s", a.time_limit_s, "End the run as TIMEOUT past this long")->check(kFinitePositive);
  cmd->add_flag("--allow-expired-station", a.allow_expired_station,
                "Run although a certificate of the station's instruments ([[certificates]]) has expired; the record and the\n"
                "report say so in red");
  add_junit_option(cmd, a.junit);
  add_wait_for_bench_option(cmd, a.wait_for_bench_s);
  add_simulated_dut_options(cmd, a.dut);
  cmd->add_option("--sim-config", a.sim_config, "--sim: the simulated stage and belt's configuration, with injected faults "
                                                "(as for sim-bench; fixtures/sim-bench/example.toml)")->check(CLI::ExistingFile);
}

// meaning: what the verdict says in words (the checkout's GO or NO-GO), right below it.
void print_summary(const rig::ProcedureResult& r, const std::string& verdict, const std::string& meaning) {
  fmt::print("\n{:<30} {:>12} {:<6} {:>10} {:>10}  {}\n", "measurement", "value", "unit", "low", "high", "outcome");
  const auto limit = [](const std::optional<double>& v) { return v ? fmt::format("{:.6g}", *v) : std::string("-"); };
  for (const rig::Measurement& m : r.measurements)
    fmt::print("{:<30} {:>12} {:<6} {:>10} {:>10}  {}\n", m.name, m.value ? fmt::format("{:.6g}", *m.value) : "-", m.unit,
               limit(m.low), limit(m.high), to_string(m.outcome));
  fmt::print("\n{}: {}{}\n", verdict, to_string(r.outcome), r.why.empty() ? "" : " (" + r.why + ")");
  if (!meaning.empty()) fmt::print("{}\n", meaning);
  fmt::print("record:   {}\nreport:   {}\n", r.record.string(), r.report.string());
  if (!r.calibration.empty()) fmt::print("calib:    {}\n", r.calibration.string());
}

// Who signs the record: --operator; else, on a simulated bench or a station whose policy is
// "login", the login name; a real run with neither is refused before anything opens.
std::string operator_of(const ProcedureArgs& a, const rig::StationConfig& station) {
  if (a.operator_name) return *a.operator_name;
  const char* login = std::getenv("USER");
  if (a.sim) return login && *login ? login : "simulation";
  if (station.operator_policy == rig::StationConfig::OperatorPolicy::kLogin) {
    if (login && *login) return login;
    throw std::invalid_argument(station.file.string() + ": [station] operator_policy is \"login\", but there is no login name ($USER): "
                                "give --operator NAME");
  }
  throw std::invalid_argument("a run on a real bench is signed by its operator: give --operator NAME (or set [station] operator_policy = "
                              "\"login\" in " + station.file.string() + " where each operator logs in as themselves)");
}

// Opens the bench (real or simulated) and runs the procedure, prints the summary, and turns the
// outcome into the exit code.
void run_procedure_and_say(const ProcedureArgs& a, const GlobalOptions& global, const std::string& kind, const std::string& verdict_label,
                           std::string& station_id) {
  if (!a.sim && !a.station) throw std::invalid_argument("say which bench: --station FILE or --sim");
  std::unique_ptr<SimulatedLdvBench> sim;
  if (a.sim)
    sim = std::make_unique<SimulatedLdvBench>(
        a.dut, a.sim_config ? fixtures::SimBenchConfig::load(*a.sim_config) : fixtures::SimBenchConfig::defaults());
  const rig::StationConfig station = sim ? sim->station() : rig::StationConfig::load(*a.station);
  station_id = station.id;
  ProcedureInputs in;
  in.kind = kind;
  in.serial = a.serial;
  in.plan = a.plan;
  in.limits = a.limits;
  in.out = a.out;
  in.calib = a.calib;
  if (a.accept_calibration_of) in.accept_calibration = rig::CalibrationAcceptance{*a.accept_calibration_of, a.accept_reason.value_or("")};
  in.db = station_database(a.db, station.results_db, station, default_results_db().string());
  in.operator_name = operator_of(a, station);
  in.command_line = global.command_line;
  in.time_limit_s = a.time_limit_s;
  in.allow_expired_station = a.allow_expired_station;
  in.bench_wait = bench_wait_of(a.wait_for_bench_s);
  const std::string shared = station_database(a.shared_db, station.results_shared, station, "");
  // The bar is named after the LDV found, which --serial may leave to the bus.
  std::optional<rig::ProgressBar> bar;
  in.ldv_opened = [&](const std::string& ldv_serial) { bar.emplace(verdict_label + " " + ldv_serial, !global.quiet); };
  in.progress = [&](double f, const std::string& doing) {
    if (bar) bar->update(f, doing);
  };
  const rig::ProcedureResult r = run_procedure_on(station, in);
  if (bar) bar->finish();
  const bool checkout = kind == "checkout";
  const bool pass = r.outcome == rig::TestOutcome::kPass;
  print_summary(r, verdict_label,
                !checkout ? "" : pass ? "GO: the stored calibration holds" : "NO-GO: do not drive with this calibration");
  fmt::print("database: {} (run {})\n", shown_database(in.db), r.run_id);
  if (a.junit) {
    write_junit_of_run(*a.junit, r);
    fmt::print("junit:    {}\n", a.junit->string());
  }
  std::fflush(stdout);
  if (!shared.empty()) sync_after_run(in.db, shared, a.sync_simulated);
  if (r.outcome != rig::TestOutcome::kPass) throw ProcedureOutcome{rig::exit_code(r.outcome)};
}

// The run, and where it could not begin (or ended by an exception), the JUnit file of why.
void run_procedure(const ProcedureArgs& a, const GlobalOptions& global, const std::string& kind, const std::string& verdict_label) {
  std::string station_id;
  with_junit_of_errors(a.junit, kind + " " + a.serial.value_or("(no LDV opened)"), kind, station_id,
                       [&] { run_procedure_and_say(a, global, kind, verdict_label, station_id); });
}

}  // namespace

std::filesystem::path default_results_db() {
  const char* data = std::getenv("XDG_DATA_HOME");
  const char* home = std::getenv("HOME");
  const std::filesystem::path base = data ? data : home ? std::filesystem::path(home) / ".local" / "share" : ".";
  return base / "ldvrig" / "results.db";
}

void add_fat_command(CLI::App& app, const GlobalOptions& global) {
  auto a = std::make_shared<ProcedureArgs>();
  a->plan = kFixtures / "plans" / "fat.toml";
  CLI::App* cmd = app.add_subcommand(
      "fat", "Factory acceptance test of an LDV: identify, signal health at rest and at speed, zero-speed output,\n"
             "speed linearity in both directions, tilt and rotation sweeps, the bench fit of dtheta1, dtheta2, scale\n"
             "and the fixture's yaw, the dynamic check with the LDV's latency, limits; writes record.json, report.html,\n"
             "calib.json and the raw captures into --out, and a row into the results database.\n"
             "Exit code 0 PASS, 1 FAIL, 2 ERROR or TIMEOUT, 3 ABORTED.");
  add_procedure_options(cmd, *a);
  cmd->callback([a, &global] { run_procedure(*a, global, "fat", "FAT"); });
}

void add_checkout_command(CLI::App& app, const GlobalOptions& global) {
  auto a = std::make_shared<ProcedureArgs>();
  a->plan = kFixtures / "plans" / "checkout.toml";
  CLI::App* cmd = app.add_subcommand(
      "checkout", "Pre-drive checkout: a short plan (under a minute) that checks a stored calibration against the\n"
                  "stage truth: the probes' outputs against the calibration's prediction, and a refit against the stored\n"
                  "parameters. Says GO (exit 0) or NO-GO (exit 1); writes record.json and report.html into --out.");
  add_procedure_options(cmd, *a);
  cmd->add_option("--calib", a->calib, "The stored calibration (calib.json of the FAT) of the LDV under test")->required()->check(CLI::ExistingFile);
  auto* accept = cmd->add_option("--accept-calibration-of", a->accept_calibration_of,
                                 "Check the LDV against the calibration of another unit, SERIAL (the calibration's provenance.dut_serial,\n"
                                 "or \"none\" for one that names no unit); refused without it, before anything moves. The record and\n"
                                 "the report state it, with --reason")
                     ->check(kSerialField);
  auto* reason = cmd->add_option("--reason", a->accept_reason, "Why another unit's calibration is checked (with --accept-calibration-of;\n"
                                                                "1..64 characters)")
                     ->check(kReasonText);
  accept->needs(reason);
  reason->needs(accept);
  cmd->callback([a, &global] { run_procedure(*a, global, "checkout", "CHECKOUT"); });
}

}  // namespace ldvrig::app
