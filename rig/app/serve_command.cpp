// ldvrig serve: the operator's station. A web page and a JSON API (docs/station-ui.md) that run the
// FAT and the checkout on this station's bench, one run at a time, and show them as they go.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <mutex>

#include "bench_wait_option.hpp"
#include "commands.hpp"
#include "finite_checks.hpp"
#include "interlocks_json.hpp"
#include "junit_output.hpp"
#include "ldvrig/base/data_dir.hpp"
#include "ldvrig/firmware_iface/ldv_device.hpp"
#include "ldvrig/rig/bench/interrupt.hpp"
#include "ldvrig/rig/files/json_file.hpp"
#include "ldvrig/rig/procedures/procedure_needs.hpp"
#include "ldvrig/rig/records/database_name.hpp"
#include "ldvrig/rig/records/run_summary_json.hpp"
#include "ldvrig/rig/station/station_server.hpp"
#include "procedure_runner.hpp"
#include "simulated_ldv_bench.hpp"
#include "station_findings.hpp"

namespace ldvrig::app {

namespace {

const std::filesystem::path kFixtures = base::data_dir(LDVRIG_FIXTURES_DIR);

struct ServeArgs {
  std::optional<std::filesystem::path> station;
  bool sim = false;
  std::string listen = "127.0.0.1:8080";
  std::optional<std::filesystem::path> token_file, tls_cert, tls_key;
  bool insecure_http = false;
  std::optional<std::string> db, shared_db;
  bool sync_simulated = false;  // --include-simulated
  std::optional<std::filesystem::path> runs_dir;
  std::filesystem::path fat_plan = kFixtures / "plans" / "fat.toml", checkout_plan = kFixtures / "plans" / "checkout.toml";
  std::filesystem::path limits = kFixtures / "limits" / "fat-limits.toml";
  std::optional<double> time_limit_s;
  std::optional<double> wait_for_bench_s;  // each run's
  double operator_idle_min = 30;  // the page forgets its operator after this long without a touch or a run
  bool allow_expired_station = false;
  std::optional<std::filesystem::path> sim_config;
  SimulatedDut dut;
};

// Where the runs' folders go unless --runs-dir says: $XDG_DATA_HOME/ldvrig/runs (~/.local/share/...).
std::filesystem::path default_runs_dir() { return default_results_db().parent_path() / "runs"; }

// HOST:PORT, [V6]:PORT; the port 0..65535.
std::pair<std::string, int> host_and_port(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) throw std::invalid_argument("--listen " + text + ": give HOST:PORT (127.0.0.1:8080; port 0 picks a free one)");
  std::string host = text.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  const std::string port = text.substr(colon + 1);
  const bool digits = !port.empty() && port.size() <= 5 && std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits || std::stoi(port) > 65535) throw std::invalid_argument("--listen " + text + ": the port must be 0..65535");
  return {host, std::stoi(port)};
}

// The station's side of the server: its bench, its LDV, its results database.
class StationSide {
 public:
  StationSide(const ServeArgs& a, const GlobalOptions& global)
      : args_(a), global_(global),
        sim_(a.sim ? std::make_unique<SimulatedLdvBench>(a.dut, a.sim_config ? fixtures::SimBenchConfig::load(*a.sim_config)
                                                                            : fixtures::SimBenchConfig::defaults())
                   : nullptr),
        station_(sim_ ? sim_->station() : rig::StationConfig::load(*a.station)),
        db_(station_database(a.db, station_.results_db, station_, default_results_db().string())),
        shared_(station_database(a.shared_db, station_.results_shared, station_, "")) {
    open_store_for_writing(db_);  // made or migrated now: a database that cannot be used is said at start, not at the first run
    // The plans and the limits against each other and the station now, not at the first scan.
    const rig::TestLimits limits = rig::TestLimits::load(a.limits);
    const rig::BenchPlan fat = rig::BenchPlan::load(a.fat_plan), checkout = rig::BenchPlan::load(a.checkout_plan);
    rig::check_before_moving(rig::ProcedureNeeds::fat(fat), fat, limits, station_);
    rig::check_before_moving(rig::ProcedureNeeds::checkout(), checkout, limits, station_);
  }

  const std::string& db() const { return db_; }
  const rig::StationConfig& station() const { return station_; }

  rig::StationBackend backend() {
    rig::StationBackend b;
    b.station = [this](bool running) { return station_json(running); };
    b.runs = [this](const std::string& serial, int limit) { return runs_json(serial, limit); };
    if (!station_.interlocks.empty()) b.interlocks = [this] { return interlocks_now(); };
    b.run = [this](const rig::RunRequest& request, const std::optional<std::filesystem::path>& calib, const std::string& id,
                   const std::filesystem::path& out, const rig::RunReporter& reporter) { return run(request, calib, id, out, reporter); };
    return b;
  }

 private:
  nlohmann::json station_json(bool running) {
    nlohmann::json j{{"id", station_.id}, {"file", station_.file.string()}, {"simulated", station_.simulated}, {"database", shown_database(db_)},
                     {"shared_database", shared_.empty() ? nlohmann::json(nullptr) : nlohmann::json(rig::without_password(shared_))},
                     {"running", running}, {"operator_idle_s", args_.operator_idle_min * 60.0}};
    j["devices"] = nlohmann::json::array();
    for (const rig::DeviceConfig* d : station_.devices())
      j["devices"].push_back({{"section", d->section}, {"name", d->link.device_name}, {"map", d->map.string()},
                              {"where", d->link.transport == rig::LinkConfig::Transport::kTcp ? d->link.host + ":" + std::to_string(d->link.port)
                                                                                              : d->link.serial_port}});
    // The bench and the LDV are read only while no run holds them.
    std::unique_lock<std::mutex> lock(bench_in_use_, std::try_to_lock);
    if (running || !lock.owns_lock()) {
      j["check"] = nullptr;
      j["ldvs"] = nullptr;
      j["interlocks"] = nullptr;
      j["note"] = "a run holds the bench: the check, the LDVs and the interlocks are read again when it has ended";
      return j;
    }
    j["interlocks"] = read_interlocks();  // as they are now, not as the cached check had them
    // The check reads every device (over RTU it holds the line about 0.5 s): a page that asks again
    // and again within kCheckKeptS gets the last one, with its age, rather than a line kept busy.
    const auto now = std::chrono::steady_clock::now();
    if (!last_check_ || now - checked_at_ > std::chrono::duration<double>(kCheckKeptS)) {
      nlohmann::json check{{"check", findings_json(station_, station_findings(station_, true, std::nullopt))},
                           {"ldvs", nlohmann::json::array()}, {"checked_at", rig::utc_now()}};
      firmware_iface::UsbContext usb;
      for (const auto& l : firmware_iface::list_ldvs(usb))
        check["ldvs"].push_back({{"bus", l.bus}, {"address", l.address}, {"serial", l.serial}});
      last_check_ = std::move(check);
      checked_at_ = now;
    }
    j.update(*last_check_);
    j["check_age_s"] = std::chrono::duration<double>(now - checked_at_).count();
    return j;
  }

  // Read on a read-only session (which writes nothing), between runs; fail-safe: interlocks that
  // cannot be read (the line held by another program) count as open.
  nlohmann::json interlocks_now() {
    const std::lock_guard<std::mutex> lock(bench_in_use_);
    return read_interlocks();
  }

  // The same, with bench_in_use_ held by the caller; null where the station has none.
  nlohmann::json read_interlocks() {
    if (station_.interlocks.empty()) return nullptr;
    try {
      rig::BenchSession session(station_, rig::SessionMode::kReadOnly);
      return interlocks_json(session);
    } catch (const std::exception& e) {
      return {{"all_hold", false}, {"open", nlohmann::json::array()}, {"why", std::string("the interlocks could not be read: ") + e.what()},
              {"failure", e.what()}, {"inputs", nlohmann::json::array()}};
    }
  }

  nlohmann::json runs_json(const std::string& serial, int limit) {
    if (!rig::is_postgres_name(db_) && !std::filesystem::exists(db_)) return nlohmann::json::array();
    rig::RunFilter filter;
    if (!serial.empty()) filter.serial = serial;
    std::vector<rig::RunSummary> runs = open_existing_store(db_)->runs(filter);
    std::stable_sort(runs.begin(), runs.end(), [](const rig::RunSummary& x, const rig::RunSummary& y) { return x.info.started > y.info.started; });
    nlohmann::json j = nlohmann::json::array();
    for (std::size_t i = 0; i < runs.size() && i < static_cast<std::size_t>(limit); ++i) j.push_back(rig::run_summary_json(runs[i]));
    return j;
  }

  nlohmann::json run(const rig::RunRequest& request, const std::optional<std::filesystem::path>& calib, const std::string& id,
                     const std::filesystem::path& out, const rig::RunReporter& reporter) {
    const std::lock_guard<std::mutex> lock(bench_in_use_);
    fmt::print("run {}: {} of {} started by {}\n", id, request.procedure, request.serial, request.operator_name);
    std::fflush(stdout);
    ProcedureInputs in;
    in.kind = request.procedure;
    in.serial = request.serial;
    in.plan = request.procedure == "fat" ? args_.fat_plan : args_.checkout_plan;
    in.limits = args_.limits;
    in.out = out;
    in.calib = calib;
    if (request.accept_calibration_of) in.accept_calibration = rig::CalibrationAcceptance{*request.accept_calibration_of, request.reason};
    in.db = db_;
    in.operator_name = request.operator_name;
    in.command_line = fmt::format("{} | POST /api/runs procedure={} serial={}", global_.command_line, request.procedure, request.serial);
    in.time_limit_s = args_.time_limit_s;
    in.allow_expired_station = args_.allow_expired_station;
    in.run_id = id;
    in.events = reporter.event;
    in.progress = reporter.progress;
    in.bench_wait = bench_wait_of(args_.wait_for_bench_s, [&](const std::string& line) { reporter.progress(0.0, line); });
    const std::filesystem::path junit = out / "junit.xml";  // beside the record, for a CI job that drives the station's API
    rig::ProcedureResult r;
    with_junit_of_errors(junit, request.procedure + " " + request.serial, request.procedure, station_.id,
                         [&] { r = run_procedure_on(station_, in); });
    write_junit_of_run(junit, r);
    fmt::print("run {}: {}{}\n", id, to_string(r.outcome), r.why.empty() ? "" : " (" + r.why + ")");
    std::fflush(stdout);
    if (!shared_.empty()) sync_after_run(db_, shared_, args_.sync_simulated);
    nlohmann::json failed = nlohmann::json::array();
    for (const rig::Measurement& m : r.measurements)
      if (m.outcome == rig::MeasurementOutcome::kFail || m.outcome == rig::MeasurementOutcome::kUnset) failed.push_back(m.name);
    nlohmann::json end{{"outcome", to_string(r.outcome)}, {"why", r.why}, {"failed", failed}, {"record", "/runs/" + id + "/record.json"},
                       {"report", "/runs/" + id + "/report.html"}, {"junit", "/runs/" + id + "/junit.xml"}};
    if (!r.calibration.empty()) end["calibration"] = "/runs/" + id + "/calib.json";
    try {  // what the encoders read as the run ended: the page shows the bench at rest
      end["bench_at_end"] = rig::read_json_file(r.record).value("bench_at_end", nlohmann::json(nullptr));
    } catch (const std::exception&) {
      end["bench_at_end"] = nullptr;
    }
    return end;
  }

  const ServeArgs& args_;
  const GlobalOptions& global_;
  std::unique_ptr<SimulatedLdvBench> sim_;
  const rig::StationConfig station_;
  const std::string db_, shared_;
  std::mutex bench_in_use_;  // a run, or the station's check (and its cache below)
  static constexpr double kCheckKeptS = 5.0;
  std::optional<nlohmann::json> last_check_;  // check, ldvs, checked_at
  std::chrono::steady_clock::time_point checked_at_;
};

}  // namespace

void add_serve_command(CLI::App& app, const GlobalOptions& global) {
  auto a = std::make_shared<ServeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "serve", "The operator's station: a web page (and a JSON API for tools) that runs the FAT and the checkout on this\n"
               "station, one run at a time, and shows them live: phases, progress, measurements, a verdict that fills\n"
               "the screen, the station's recent runs with their reports (docs/station-ui.md). Prints the address and\n"
               "serves until SIGINT or SIGTERM, which ends a run in progress as ABORTED with the bench at rest; exit 3.");
  auto* st = cmd->add_option("--station", a->station, "Station configuration (TOML)")->check(CLI::ExistingFile);
  auto* sim = cmd->add_flag("--sim", a->sim, "On the simulated bench: stage and belt over Modbus TCP on loopback, an emulated LDV");
  st->excludes(sim);
  cmd->add_option("--listen", a->listen, "HOST:PORT to listen on (port 0 picks a free one); any address but loopback needs --token-file")
      ->capture_default_str();
  cmd->add_option("--token-file", a->token_file, "A file (mode 600) whose first line is the token every request must carry\n"
                                                 "(Authorization: Bearer TOKEN); the page asks for it once")
      ->check(CLI::ExistingFile);
  auto* cert = cmd->add_option("--tls-cert", a->tls_cert, "Serve HTTPS with this certificate (PEM, the chain after it): needed off loopback,\n"
                                                          "where the token would otherwise travel in clear")
                   ->check(CLI::ExistingFile);
  auto* key = cmd->add_option("--tls-key", a->tls_key, "The certificate's private key (PEM, readable by this user only)")->check(CLI::ExistingFile);
  cert->needs(key);
  key->needs(cert);
  cmd->add_flag("--insecure-http", a->insecure_http, "Off loopback, serve plain HTTP all the same (the token travels in clear)")
      ->excludes(cert);
  cmd->add_option("--db", a->db, "Results database: a SQLite file or a PostgreSQL URI (default: the station's [results] db,\n"
                                 "else " + default_results_db().string() + ")");
  cmd->add_option("--shared-db", a->shared_db, "The factory's shared results database, which each run is synced to once it has ended\n"
                                               "(default: the station's [results] shared)");
  cmd->add_flag("--include-simulated", a->sync_simulated, "Sync runs to the shared database also when the bench is simulated, whose runs\n"
                                                         "are left out by default");
  cmd->add_option("--runs-dir", a->runs_dir, "Folder of the runs' folders (record, report, calib.json, captures)\n"
                                             "(default: " + default_runs_dir().string() + ")");
  cmd->add_option("--fat-plan", a->fat_plan, "The FAT's bench plan (TOML)")->check(CLI::ExistingFile)->capture_default_str();
  cmd->add_option("--checkout-plan", a->checkout_plan, "The checkout's bench plan (TOML)")->check(CLI::ExistingFile)->capture_default_str();
  cmd->add_option("--limits", a->limits, "Limits file (TOML)")->check(CLI::ExistingFile)->capture_default_str();
  cmd->add_option("--time-limit-s", a->time_limit_s, "End a run as TIMEOUT past this long")->check(kFinitePositive);
  add_wait_for_bench_option(cmd, a->wait_for_bench_s);
  cmd->add_option("--operator-idle-min", a->operator_idle_min,
                  "The page asks for the operator again after the station has been idle this long (no touch, no key,\n"
                  "no run): a shift change does not sign the next shift's runs with the last name")
      ->check(kFinitePositive)
      ->check(finite_in(0.0, 24 * 60.0))
      ->capture_default_str();
  cmd->add_flag("--allow-expired-station", a->allow_expired_station,
                "Run although a certificate of the station's instruments has expired (the record and the report say so)");
  add_simulated_dut_options(cmd, a->dut);
  cmd->add_option("--sim-config", a->sim_config, "--sim: the simulated stage and belt's configuration (as for sim-bench)")->check(CLI::ExistingFile);
  cmd->callback([a, &global] {
    if (!a->sim && !a->station) throw std::invalid_argument("say which bench: --station FILE or --sim");
    const auto [host, port] = host_and_port(a->listen);
    rig::StationServerOptions options;
    options.host = host;
    options.port = port;
    if (a->token_file) options.token = rig::read_token_file(a->token_file->string());
    if (a->tls_cert) options.tls_cert = *a->tls_cert;
    if (a->tls_key) options.tls_key = *a->tls_key;
    options.insecure_http = a->insecure_http;
    options.runs_dir = std::filesystem::absolute(a->runs_dir ? *a->runs_dir : default_runs_dir());
    StationSide side(*a, global);
    // A client that goes away mid-answer is that client's end, not the server's: over TLS OpenSSL
    // writes with write(), which would raise SIGPIPE (plain HTTP sends with MSG_NOSIGNAL).
    std::signal(SIGPIPE, SIG_IGN);
    rig::StationServer server(options, side.backend());
    const int bound = server.bind();
    const std::string shown = host.find(':') != std::string::npos ? "[" + host + "]" : host;
    const std::string file = side.station().file.string();  // "(simulated bench)" for --sim
    fmt::print("station:  {} {}\ndatabase: {}\nruns:     {}\nlistening on {}://{}:{}/\n", side.station().id,
               file.starts_with("(") ? file : "(" + file + ")", shown_database(side.db()), options.runs_dir.string(),
               options.tls_cert.empty() ? "http" : "https", shown, bound);
    std::fflush(stdout);
    server.serve_until([] { return rig::interrupt_signal() != 0; });
    fmt::print("stopped by {}\n", rig::signal_name(rig::interrupt_signal()));
    std::fflush(stdout);
    throw ProcedureOutcome{3};
  });
}

}  // namespace ldvrig::app
