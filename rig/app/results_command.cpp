// ldvrig results list|show|export: the results database, by DUT serial, station, date and outcome.
#include <fmt/format.h>

#include <cctype>
#include <cstring>
#include <fstream>
#include <set>

#include "commands.hpp"
#include "procedure_runner.hpp"
#include "ldvrig/rig/procedures/test_run.hpp"
#include "ldvrig/rig/records/run_summary_json.hpp"
#include "ldvrig/rig/files/whole_file.hpp"
#include "ldvrig/rig/records/database_name.hpp"
#include "ldvrig/rig/records/fleet_report.hpp"
#include "ldvrig/rig/records/fleet_stats.hpp"
#include "ldvrig/rig/records/record_check.hpp"
#include "ldvrig/rig/records/result_store.hpp"

namespace ldvrig::app {

namespace {

struct ResultsArgs {
  std::string db = default_results_db().string();
  std::optional<std::filesystem::path> station;  // --station FILE: that station's database ([results] db) instead of --db
  rig::RunFilter filter;
  bool json = false;
  bool include_simulated = false;  // stats, report, sync: runs on a simulated bench too
  std::string run_id, format = "csv";
  std::optional<std::filesystem::path> out;
};

// --since and --until: a date or a time in UTC, as the database stores them. A bare --until date
// means the end of that day.
// 2026-12-01, 2026-12-01T08:00, 2026-12-01T08:00:00, each with an optional Z. (By hand: GCC 12's
// std::regex trips -Wmaybe-uninitialized under the sanitizers.)
std::string iso_time_error(const std::string& v) {
  const auto form = [&](const std::string& pattern) {  // 'd' a digit, anything else itself
    if (v.size() != pattern.size() && !(v.size() == pattern.size() + 1 && v.back() == 'Z' && pattern.size() > 10)) return false;
    for (std::size_t i = 0; i < pattern.size(); ++i)
      if (pattern[i] == 'd' ? !std::isdigit(static_cast<unsigned char>(v[i])) : v[i] != pattern[i]) return false;
    return true;
  };
  return form("dddd-dd-dd") || form("dddd-dd-ddTdd:dd") || form("dddd-dd-ddTdd:dd:dd")
             ? std::string()
             : "must be an ISO 8601 date or UTC time: 2026-12-01 or 2026-12-01T08:00:00Z";
}
const CLI::Validator kSince([](std::string& v) { return iso_time_error(v); }, "ISO 8601");
const CLI::Validator kUntil(
    [](std::string& v) {
      std::string error = iso_time_error(v);
      if (error.empty() && v.size() == 10) v += "T23:59:59Z";
      return error;
    },
    "ISO 8601");

constexpr const char* kDbHelp = "Results database: a SQLite file, or a PostgreSQL URI (postgresql://user@host/db, service=NAME)";

// --db, or --station FILE for the database that station file names, as every command's --station means a station file.
void add_database_options(CLI::App* cmd, ResultsArgs& a) {
  auto* db = cmd->add_option("--db", a.db, kDbHelp)->capture_default_str();
  cmd->add_option("--station", a.station, "A station file: its [results] db (else the default above) instead of --db")
      ->check(CLI::ExistingFile)
      ->excludes(db);
  cmd->parse_complete_callback([&a] {  // before the command runs: db is the station's from here on
    if (!a.station) return;
    const rig::StationConfig c = rig::StationConfig::load(*a.station);
    a.db = station_database(std::nullopt, c.results_db, c, default_results_db().string());
  });
}

void add_filter_options(CLI::App* cmd, ResultsArgs& a) {
  add_database_options(cmd, a);
  cmd->add_option("--serial", a.filter.serial, "Only this DUT serial number");
  cmd->add_option("--station-id", a.filter.station, "Only this station id (a station's [station] id)");
  cmd->add_option("--outcome", a.filter.outcome, "Only this outcome")->check(CLI::IsMember({"PASS", "FAIL", "ERROR", "TIMEOUT", "ABORTED"}));
  cmd->add_option("--kind", a.filter.kind, "Only this procedure")->check(CLI::IsMember({"fat", "checkout"}));
  cmd->add_option("--since", a.filter.since, "Started at or after (ISO 8601, UTC: 2026-12-01 or 2026-12-01T08:00:00Z)")->check(kSince);
  cmd->add_option("--until", a.filter.until, "Started at or before (ISO 8601, UTC; a date: to the end of that day)")->transform(kUntil);
}

// Stats, the fleet page and sync are about the product: runs on a simulated bench (--sim, a station
// file with simulated = true) are left out unless asked for.
void add_simulated_option(CLI::App* cmd, ResultsArgs& a) {
  cmd->add_flag("--include-simulated", a.include_simulated, "Count runs on a simulated bench too (left out by default)");
}
rig::RunFilter product_filter(const ResultsArgs& a) {
  rig::RunFilter f = a.filter;
  if (!a.include_simulated) f.simulated = false;
  return f;
}

// A database written by an older ldvrig may hold text that is not UTF-8: shown with U+FFFD rather
// than failing the whole listing.
std::string as_text(const nlohmann::json& j) { return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace); }

}  // namespace

std::unique_ptr<rig::ResultStore> open_existing_store(const std::string& name) {
  if (rig::is_postgres_name(name)) return rig::open_postgres_store(name);
  const std::filesystem::path db(name);
  if (!std::filesystem::exists(db)) throw std::runtime_error(db.string() + ": no results database (a fat or checkout run makes one; --db names another)");
  // Reading results never turns another file into a database: it must already be one.
  if (!std::filesystem::is_regular_file(db)) throw std::runtime_error(db.string() + ": not a file, so not a results database");
  std::ifstream in(db, std::ios::binary);
  char magic[16] = {};
  in.read(magic, sizeof magic);
  if (in.gcount() != sizeof magic || std::memcmp(magic, "SQLite format 3", 16) != 0)
    throw std::runtime_error(db.string() + (std::filesystem::file_size(db) == 0 ? ": an empty file" : ": not an SQLite file") +
                             ", not a results database (--db names the database of fat and checkout runs)");
  return rig::open_sqlite_store(db);
}

namespace {

std::string filter_text(const rig::RunFilter& f) {
  std::string out;
  for (const auto& [name, v] : {std::pair{"serial", f.serial}, {"station", f.station}, {"outcome", f.outcome}, {"kind", f.kind},
                                {"since", f.since}, {"until", f.until}})
    if (v) out += fmt::format("{}{} {}", out.empty() ? "" : ", ", name, *v);
  if (f.simulated) out += fmt::format("{}{}", out.empty() ? "" : ", ", *f.simulated ? "simulated benches only" : "real benches only");
  return out;
}

nlohmann::json optional_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

nlohmann::json stats_json(const rig::FleetStats& s) {
  nlohmann::json j{{"runs", s.runs}, {"measurements", nlohmann::json::array()}, {"yields", nlohmann::json::array()},
                   {"failed_runs", nlohmann::json::array()}};
  for (const rig::MeasurementStats& m : s.measurements)
    j["measurements"].push_back({{"name", m.name}, {"unit", m.unit}, {"count", m.count}, {"mean", m.mean}, {"sd", m.sd}, {"min", m.min},
                                 {"max", m.max}, {"low", optional_json(m.low)}, {"high", optional_json(m.high)},
                                 {"cpk", optional_json(m.cpk)}, {"cpk_95", m.cpk ? nlohmann::json{*m.cpk_low, *m.cpk_high} : nlohmann::json(nullptr)},
                                 {"capability_count", m.capability_count}, {"limits_versions", m.limits_versions},
                                 {"limits_differ", m.limits_differ}});
  for (const rig::YieldRow& y : s.yields)
    j["yields"].push_back({{"by", y.by}, {"key", y.key}, {"kind", y.kind}, {"runs", y.runs}, {"aborted", y.aborted}, {"duts", y.duts},
                           {"first_attempts", y.first_attempts}, {"first_pass", y.first_pass}, {"final_pass", y.final_pass},
                           {"retests", y.retests},
                           {"first_pass_yield", y.first_attempts ? nlohmann::json(y.first_pass_yield()) : nlohmann::json(nullptr)}, {"final_yield", y.final_yield()},
                           {"retest_rate", y.retest_rate()}});
  for (const rig::FailedRun& f : s.failures) {
    nlohmann::json failed = nlohmann::json::array();
    for (const rig::Measurement& m : f.failed)
      failed.push_back(rig::measurement_json(m));
    j["failed_runs"].push_back({{"run", f.run.info.id}, {"dut_serial", f.run.info.dut_serial}, {"station_id", f.run.info.station_id},
                                {"started", f.run.info.started}, {"outcome", f.run.outcome}, {"failed", failed}, {"why", f.why}});
  }
  return j;
}

void print_stats(const rig::FleetStats& s, const std::string& source) {
  const auto opt = [](const std::optional<double>& v, const char* form = "{:.6g}") { return v ? fmt::format(fmt::runtime(form), *v) : std::string("-"); };
  fmt::print("{} finished runs in {}\n\n{:<30} {:<6} {:>5} {:>12} {:>11} {:>12} {:>12} {:>10} {:>10} {:>19}  {}\n", s.runs, source,
             "measurement", "unit", "n", "mean", "sd", "min", "max", "low", "high", "Cpk [95 %]", "limits versions (runs)");
  for (const rig::MeasurementStats& m : s.measurements) {
    std::string versions;
    for (const auto& [v, n] : m.limits_versions) versions += fmt::format("{}{} ({})", versions.empty() ? "" : ", ", v, n);
    fmt::print("{:<30} {:<6} {:>5} {:>12.6g} {:>11.4g} {:>12.6g} {:>12.6g} {:>10} {:>10} {:>19}  {}{}\n", m.name, m.unit, m.count, m.mean,
               m.sd, m.min, m.max, opt(m.low), opt(m.high), rig::capability_text(m), versions,
               m.limits_differ ? " (some runs judged against other limits)" : "");
  }
  fmt::print("\n{:<8} {:<44} {:<9} {:>5} {:>7} {:>5} {:>17} {:>12} {:>12}\n", "yield by", "", "procedure", "runs", "aborted", "DUTs",
             "first-pass yield", "final yield", "retest rate");
  for (const rig::YieldRow& y : s.yields)  // 44: a limits file's "NAME VERSION (sha256 1a2b3c4d5e6f)"
    fmt::print("{:<8} {:<44} {:<9} {:>5} {:>7} {:>5} {:>17} {:>10.1f} % {:>10.1f} %\n", y.by, y.key, y.kind, y.runs, y.aborted, y.duts,
               y.first_attempts ? fmt::format("{:.1f} %", 100 * y.first_pass_yield()) : "- (no 1st)", 100 * y.final_yield(),
               100 * y.retest_rate());
  fmt::print("(ABORTED runs are left out of the yields; ERROR and TIMEOUT count as not passed. First-pass yield: of the DUTs whose\n"
             " first attempt is in the group; final yield: their last run in it; retest rate: the runs that were a retest)\n");
  fmt::print("\n{} run{} did not pass\n", s.failures.size(), s.failures.size() == 1 ? "" : "s");
  for (const rig::FailedRun& f : s.failures) {
    std::string what;
    for (const rig::Measurement& m : f.failed)
      what += fmt::format("{}{} = {} {} (limits {} .. {})", what.empty() ? "" : "; ", m.name, opt(m.value), m.unit, opt(m.low), opt(m.high));
    fmt::print("  {} {:<12} {:<14} {:<8} {}\n", f.run.info.started, f.run.info.station_id, f.run.info.dut_serial, f.run.outcome,
               what.empty() ? f.why : what);
  }
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;  // RFC 4180: these need quotes
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

void add_results_command(CLI::App& app, const GlobalOptions& global) {
  CLI::App* results = app.add_subcommand("results", "The results database: list runs, show one, export measurements, verify a record against its\n"
                                                "captures, sync a station's runs into the factory's database, statistics and the fleet report");
  results->require_subcommand(1);

  auto la = std::make_shared<ResultsArgs>();
  CLI::App* list = results->add_subcommand("list", "List runs (filters: --serial, --station-id, --outcome, --kind, --since, --until)");
  add_filter_options(list, *la);
  list->add_flag("--json", la->json, "Print JSON");
  list->callback([la] {
    const auto store = open_existing_store(la->db);
    const auto runs = store->runs(la->filter);
    if (la->json) {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& r : runs) j.push_back(rig::run_summary_json(r));
      fmt::print("{}\n", as_text(j));
      return;
    }
    // A station's own database says which runs are not yet in a shared one; the shared one, where each came from.
    const bool local = !rig::is_postgres_name(la->db);
    std::size_t unsynced = 0;
    fmt::print("{:<44} {:<9} {:<14} {:>7} {:<12} {:<10} {:<21} {:<13} {}\n", "run", "kind", "DUT", "attempt", "station", "bench", "started",
               "outcome", local ? "synced" : "");
    for (const auto& r : runs) {
      const bool finished = !r.outcome.empty();
      unsynced += finished && r.synced_to.empty() && !r.info.simulated ? 1 : 0;
      fmt::print("{:<44} {:<9} {:<14} {:>7} {:<12} {:<10} {:<21} {:<13} {}\n", r.info.id, r.info.kind, r.info.dut_serial,
                 r.info.attempt > 0 ? std::to_string(r.info.attempt) : "-", r.info.station_id,
                 r.info.simulated ? "simulated" : "real", r.info.started, finished ? r.outcome : "(unfinished)",
                 !local ? "" : !finished ? "-" : r.synced_to.empty() ? "no" : "yes");
    }
    fmt::print("{} runs", runs.size());
    if (local) fmt::print("; {} finished run{} of a real bench not yet synced to a shared database", unsynced, unsynced == 1 ? "" : "s");
    fmt::print("\n");
  });

  auto sa = std::make_shared<ResultsArgs>();
  CLI::App* show = results->add_subcommand("show", "Show one run: its phases and measurements");
  show->add_option("run", sa->run_id, "Run id (from results list)")->required();
  add_database_options(show, *sa);
  show->add_flag("--json", sa->json, "Print JSON");
  show->callback([sa] {
    const auto store = open_existing_store(sa->db);
    rig::RunFilter all;
    std::optional<rig::RunSummary> run;
    for (const auto& r : store->runs(all))
      if (r.info.id == sa->run_id) run = r;
    if (!run) throw std::runtime_error(shown_database(sa->db) + ": no run '" + sa->run_id + "'");
    nlohmann::json j = rig::run_summary_json(*run);
    for (const rig::PhaseRecord& p : store->phases(sa->run_id)) {
      nlohmann::json ms = nlohmann::json::array();
      for (const rig::Measurement& m : p.measurements) ms.push_back(rig::measurement_json(m));
      j["phases"].push_back({{"name", p.name}, {"outcome", to_string(p.outcome)}, {"error", p.error}, {"measurements", ms}});
    }
    if (sa->json) {
      fmt::print("{}\n", as_text(j));
      return;
    }
    fmt::print("{} {} of {} at {}: {}\n", run->info.kind, run->info.id, run->info.dut_serial, run->info.station_id, j["outcome"].get<std::string>());
    for (const auto& p : j["phases"]) {
      fmt::print("  {:<20} {}{}\n", p["name"].get<std::string>(), p["outcome"].get<std::string>(),
                 p["error"].get<std::string>().empty() ? "" : ": " + p["error"].get<std::string>());
      for (const auto& m : p["measurements"])
        fmt::print("      {:<30} {:>12} {:<6} {}\n", m["name"].get<std::string>(), m["value"].dump(), m["unit"].get<std::string>(),
                   m["outcome"].get<std::string>());
    }
  });

  auto va = std::make_shared<ResultsArgs>();
  auto record = std::make_shared<std::optional<std::filesystem::path>>();
  CLI::App* verify = results->add_subcommand(
      "verify", "Check a run's record against its captures: every capture it lists must still have the size and the\n"
                "SHA-256 the record gives. Exit 0 when all match, 1 naming each that does not, 2 when the record\n"
                "cannot be read. Give the run (its record is found in the database) or --record FILE.");
  auto* run_opt = verify->add_option("run", va->run_id, "Run id (from results list)");
  auto* record_opt = verify->add_option("--record", *record, "A record.json, wherever it is now")->check(CLI::ExistingFile);
  run_opt->excludes(record_opt);
  add_database_options(verify, *va);
  verify->add_flag("--json", va->json, "Print JSON");
  verify->callback([va, record] {
    std::filesystem::path file;
    if (*record) {
      file = **record;
    } else if (!va->run_id.empty()) {
      const auto store = open_existing_store(va->db);
      for (const auto& r : store->runs({}))
        if (r.info.id == va->run_id) file = r.info.record_path;
      if (file.empty()) throw std::runtime_error(shown_database(va->db) + ": no run '" + va->run_id + "'");
    } else {
      throw std::invalid_argument("say which record: a run id or --record FILE");
    }
    // A record in the run's folder that is another run's (the folder reused) proves nothing of this run.
    if (!va->run_id.empty()) {
      const std::string held = rig::record_run_id(file);
      if (held != va->run_id) {
        const std::string why = file.string() + " is the record of run " + held + ", not of run " + va->run_id +
                                ": its folder was reused by a later run, and the captures beside it are not this run's";
        if (va->json) fmt::print("{}\n", nlohmann::json{{"record", file.string()}, {"run", va->run_id}, {"record_run", held},
                                                        {"all_match", false}, {"problem", why}}.dump(2));
        else fmt::print("DIFFER {}\n", why);
        throw ProcedureOutcome{1};
      }
    }
    const std::vector<rig::CaptureCheck> checks = rig::check_record_captures(file);
    std::size_t bad = 0;
    nlohmann::json j = nlohmann::json::array();
    for (const rig::CaptureCheck& c : checks) {
      bad += c.matches ? 0 : 1;
      j.push_back({{"file", c.file}, {"bytes", c.recorded_bytes}, {"sha256", c.recorded_sha256}, {"matches", c.matches},
                   {"problem", c.problem}});
      if (!va->json) fmt::print("{:<6} {}{}\n", c.matches ? "ok" : "DIFFER", c.file, c.matches ? "" : ": " + c.problem);
    }
    if (va->json) fmt::print("{}\n", nlohmann::json{{"record", file.string()}, {"captures", j}, {"all_match", bad == 0}}.dump(2));
    else fmt::print("{}: {} of {} captures match the record\n", file.string(), checks.size() - bad, checks.size());
    if (bad > 0) throw ProcedureOutcome{1};
  });

  auto ya = std::make_shared<ResultsArgs>();
  auto to = std::make_shared<std::string>();
  CLI::App* sync = results->add_subcommand(
      "sync", "Upload the finished runs of a station's database (--db) that the shared one (--to) lacks: each run whole,\n"
              "in one transaction, or not at all. Idempotent (a second sync uploads nothing) and resumable (a sync cut\n"
              "short is finished by the next). Unfinished runs are not uploaded, nor runs on a simulated bench unless\n"
              "--include-simulated. Exit 0 done, 2 when it could not finish.");
  add_database_options(sync, *ya);
  sync->add_flag("--include-simulated", ya->include_simulated, "Upload runs on a simulated bench too (left out by default)");
  sync->add_option("--to", *to, "The shared database: a PostgreSQL URI (postgresql://station@host/results) or a SQLite file")->required();
  sync->add_flag("--json", ya->json, "Print JSON");
  sync->callback([ya, to, &global] {
    if (shown_database(ya->db) == shown_database(*to)) throw std::invalid_argument("--to names the database --db names: sync needs two");
    const rig::SyncReport r = sync_databases(ya->db, *to, ya->include_simulated, !global.quiet && !ya->json);
    if (ya->json) {
      fmt::print("{}\n", nlohmann::json{{"from", shown_database(ya->db)}, {"to", shown_database(*to)}, {"uploaded", r.uploaded},
                                        {"already_there", r.already_there}, {"synced_before", r.before}, {"unfinished", r.unfinished},
                                        {"simulated_left_out", r.simulated}}
                             .dump(2));
      return;
    }
    fmt::print("{} -> {}: {} uploaded, {} already there, {} synced before{}{}\n", shown_database(ya->db), shown_database(*to), r.uploaded,
               r.already_there, r.before,
               r.unfinished ? fmt::format("; {} unfinished (running, or ended by a crash) not uploaded", r.unfinished) : "",
               r.simulated ? fmt::format("; {} of a simulated bench left out (--include-simulated uploads them)", r.simulated) : "");
  });

  auto ta = std::make_shared<ResultsArgs>();
  CLI::App* stats = results->add_subcommand(
      "stats", "Statistics of the finished runs that pass the filters: per measurement count, mean, standard deviation,\n"
               "min, max and Cpk against the limits in force (the latest run's), and the limits versions the runs used;\n"
               "first-pass and final yield per station, plan and limits version; the runs that did not pass and why");
  add_filter_options(stats, *ta);
  add_simulated_option(stats, *ta);
  stats->add_flag("--json", ta->json, "Print JSON");
  stats->callback([ta] {
    const auto store = open_existing_store(ta->db);
    const std::vector<rig::FleetRun> runs = rig::load_fleet(*store, product_filter(*ta));
    const rig::FleetStats s = rig::fleet_stats(runs);
    if (ta->json) {
      fmt::print("{}\n", as_text(stats_json(s)));
      return;
    }
    print_stats(s, shown_database(ta->db) + (ta->include_simulated ? " (simulated benches included)"
                                                                   : " (real benches: --include-simulated adds simulated ones)"));
  });

  auto ra = std::make_shared<ResultsArgs>();
  CLI::App* report = results->add_subcommand(
      "report", "The fleet report: one self-contained HTML page over the finished runs that pass the filters: yield over\n"
                "time and per station, plan and limits version; for dtheta1, dtheta2, scale, latency and the fit's sigmas an\n"
                "individuals control chart, a histogram against the limits and the stations compared (one that stands\n"
                "apart is named); the runs that did not pass");
  add_filter_options(report, *ra);
  add_simulated_option(report, *ra);
  report->add_option("--out", ra->out, "The page to write (fleet.html)")->required();
  report->callback([ra] {
    const auto store = open_existing_store(ra->db);
    const rig::RunFilter filter = product_filter(*ra);
    const std::vector<rig::FleetRun> runs = rig::load_fleet(*store, filter);
    if (runs.empty())
      throw std::runtime_error(shown_database(ra->db) + ": no finished run passes the filters" +
                               (ra->include_simulated ? "" : " (runs on a simulated bench are left out: --include-simulated counts them)") +
                               ": no report to make");
    const rig::FleetStats s = rig::fleet_stats(runs);
    rig::write_fleet_report(runs, s, shown_database(ra->db), filter_text(filter), *ra->out);
    std::set<std::string> stations;
    for (const rig::FleetRun& r : runs) stations.insert(r.run.info.station_id);
    fmt::print("wrote {} ({} runs, {} station{})\n", ra->out->string(), s.runs, stations.size(), stations.size() == 1 ? "" : "s");
  });

  auto ea = std::make_shared<ResultsArgs>();
  CLI::App* exp = results->add_subcommand("export", "Export the measurements of the runs that pass the filters, as CSV or JSON");
  add_filter_options(exp, *ea);
  exp->add_option("--format", ea->format, "csv or json")->check(CLI::IsMember({"csv", "json"}))->capture_default_str();
  exp->add_option("--out", ea->out, "Output file (default: standard output)");
  exp->callback([ea] {
    const auto store = open_existing_store(ea->db);
    std::string text;
    nlohmann::json j = nlohmann::json::array();
    if (ea->format == "csv")
      text = "run,kind,dut_serial,station_id,started,run_outcome,phase,measurement,value,unit,low,high,outcome,simulated\n";
    for (const auto& r : store->runs(ea->filter)) {
      for (const rig::PhaseRecord& p : store->phases(r.info.id)) {
        for (const rig::Measurement& m : p.measurements) {
          const auto num = [](const std::optional<double>& v) { return v ? fmt::format("{:.9g}", *v) : std::string(); };
          if (ea->format == "csv") {
            text += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(r.info.id), csv_field(r.info.kind),
                                csv_field(r.info.dut_serial), csv_field(r.info.station_id), csv_field(r.info.started), csv_field(r.outcome),
                                csv_field(p.name), csv_field(m.name), num(m.value), csv_field(m.unit), num(m.low), num(m.high),
                                csv_field(to_string(m.outcome)), r.info.simulated ? "true" : "false");
          } else {
            j.push_back({{"run", r.info.id}, {"dut_serial", r.info.dut_serial}, {"station_id", r.info.station_id}, {"started", r.info.started},
                         {"phase", p.name}, {"measurement", m.name}, {"value", m.value ? nlohmann::json(*m.value) : nlohmann::json(nullptr)},
                         {"unit", m.unit}, {"outcome", to_string(m.outcome)}, {"simulated", r.info.simulated}});
          }
        }
      }
    }
    if (ea->format == "json") text = as_text(j) + "\n";
    if (!ea->out) {
      fmt::print("{}", text);
      return;
    }
    rig::write_file_whole(*ea->out, [&](std::FILE* f) { std::fwrite(text.data(), 1, text.size(), f); });
    fmt::print(stderr, "wrote {} ({} bytes)\n", ea->out->string(), text.size());
  });
}

}  // namespace ldvrig::app
