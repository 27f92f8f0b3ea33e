#pragma once
// The subcommands of ldvrig. Each add_* registers its subcommand and the work it runs; the
// run_* functions are shared between commands (the paper reproduction runs the others).
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ldvrig/nav/inertial/navigation_run.hpp"
#include "ldvrig/nav/velocity_aided/ldv_calibration.hpp"
#include "ldvrig/nav/simulator/scenario.hpp"
#include "ldvrig/rig/nav_files/drive_metadata.hpp"
#include "ldvrig/rig/records/result_store.hpp"
#include "ldvrig/rig/records/result_sync.hpp"

namespace ldvrig::app {

struct GlobalOptions {
  bool quiet = false;
  std::string command_line;
};

// The options every command over a drive folder takes: the folder, --out and --static-s.
void add_drive_options(CLI::App* cmd, std::filesystem::path& drive, std::filesystem::path& out,
                       std::optional<double>& static_s, const std::string& out_help);

void add_sim_drive_command(CLI::App& app, const GlobalOptions& global);
void add_ins_command(CLI::App& app, const GlobalOptions& global);
void add_dr_command(CLI::App& app, const GlobalOptions& global);
void add_calibrate_command(CLI::App& app, const GlobalOptions& global);
void add_paper_command(CLI::App& app, const GlobalOptions& global);
void add_stage_command(CLI::App& app, const GlobalOptions& global);
void add_belt_command(CLI::App& app, const GlobalOptions& global);
void add_bench_command(CLI::App& app, const GlobalOptions& global);
void add_modbus_command(CLI::App& app, const GlobalOptions& global);
void add_station_command(CLI::App& app, const GlobalOptions& global);
void add_sim_bench_command(CLI::App& app, const GlobalOptions& global);
void add_ldv_command(CLI::App& app, const GlobalOptions& global);
void add_fat_command(CLI::App& app, const GlobalOptions& global);
void add_checkout_command(CLI::App& app, const GlobalOptions& global);
void add_results_command(CLI::App& app, const GlobalOptions& global);
void add_plan_command(CLI::App& app, const GlobalOptions& global);
void add_navigate_command(CLI::App& app, const GlobalOptions& global);
void add_serve_command(CLI::App& app, const GlobalOptions& global);
void add_import_command(CLI::App& app, const GlobalOptions& global);

// Where results go unless --db says otherwise: $XDG_DATA_HOME/ldvrig/results.db (~/.local/share/...).
std::filesystem::path default_results_db();
// A results database to read: a PostgreSQL name, or a file that must already be a SQLite database.
std::unique_ptr<rig::ResultStore> open_existing_store(const std::string& db);
// A results database to write to: a PostgreSQL name, or a SQLite file (its folder made).
std::unique_ptr<rig::ResultStore> open_store_for_writing(const std::string& db);
// A database as ldvrig shows it: a file's absolute path, a PostgreSQL name without its password.
std::string shown_database(const std::string& db);
// results sync: every finished run of from that to lacks, uploaded; progress on stderr where asked.
// Throws, saying how far it got, when it cannot finish.
rig::SyncReport sync_databases(const std::string& from, const std::string& to, bool include_simulated, bool progress);

// A procedure ended FAIL, ERROR or ABORTED: main() exits with its code (the summary is printed).
struct ProcedureOutcome {
  int exit_code;
};

// Writes a simulated drive folder (CSV files and drive.json); returns drive.json's content.
nlohmann::json run_sim_drive(const nav::ScenarioConfig& config, const std::filesystem::path& out,
                             const GlobalOptions& global);
// What every navigation run over a drive shares: its options from drive.json (or --static-s), and
// its output (out as JSON, the error series beside it) with the one-line summary.
nav::NavRunOptions run_options(const rig::DriveInfo& info, std::optional<double> static_s);
// The calibration filter's options as the command line gave them, completed from drive.json
// (the LDV's design and rate, the odometer's rate, the antenna, the no-slip point, the IMU's sheet).
nav::CalibrationOptions filter_options_for(const rig::DriveInfo& info, const nav::NavRunOptions& run, nav::CalibrationOptions filter);
// Notes on stderr of what the run met (nav_run_json's): a static period that moved, IMU gaps.
void print_run_notes(const nlohmann::json& nav_run);
nlohmann::json finish_nav_output(nlohmann::json j, const nav::NavRunResult& r, const std::filesystem::path& out);
void print_nav_summary(const char* what, const nlohmann::json& j, const std::filesystem::path& out);
// START_S:DURATION_S, as --gnss-outage and --outage take it; the error names the option.
nav::GnssOutage parse_outage(const std::string& text, const std::string& option);

// Pure INS over a drive; writes out (JSON) and its error series; returns the JSON.
nlohmann::json run_ins(const std::filesystem::path& drive, const std::filesystem::path& out,
                       std::optional<double> static_s, const GlobalOptions& global);
// The Kalman calibration over a drive; writes out (calib.json) and its convergence series, prints
// its warnings; returns the JSON.
nlohmann::json run_calibration(const std::filesystem::path& drive, const std::filesystem::path& out,
                               std::optional<double> static_s, const GlobalOptions& global,
                               nav::VelocitySensor sensor = nav::VelocitySensor::ldv);

// Dead reckoning with the design values (no calib) or the parameters of a calib.json; with
// imu_biases, the calib.json's IMU biases are taken out of the IMU's samples first. The sensor:
// as asked, else the calib.json's, else the LDV where the drive has ldv.csv, else the odometer.
nlohmann::json run_dr(const std::filesystem::path& drive, const std::optional<std::filesystem::path>& calib,
                      const std::filesystem::path& out, std::optional<double> static_s, const GlobalOptions& global,
                      bool imu_biases = false, std::optional<nav::VelocitySensor> sensor = std::nullopt);
// The odometer's noise and model options of calibrate and navigate (ldv_calibration.hpp).
void add_odometer_model_options(CLI::App* cmd, nav::CalibrationOptions& filter);
// --velocity-sensor ldv|odometer, and the rule above that picks one where it is not given.
void add_velocity_sensor_option(CLI::App* cmd, std::optional<nav::VelocitySensor>& sensor);
const std::map<std::string, nav::VelocitySensor>& velocity_sensor_names();  // "ldv", "odometer"
nav::VelocitySensor velocity_sensor_for(const std::filesystem::path& drive, std::optional<nav::VelocitySensor> asked,
                                        const std::optional<rig::CalibrationFile>& calib);

}  // namespace ldvrig::app
