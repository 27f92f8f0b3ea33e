// ldvrig ins and ldvrig dr: pure inertial navigation and dead reckoning (LDV or odometer) over a drive.
#include <fmt/format.h>

#include <numbers>

#include "commands.hpp"
#include "finite_checks.hpp"
#include "ldvrig/nav/inertial/pure_ins.hpp"
#include "ldvrig/nav/velocity_aided/dead_reckoning.hpp"
#include "ldvrig/nav/velocity_aided/ldv_calibration.hpp"
#include "ldvrig/rig/files/json_file.hpp"
#include "ldvrig/rig/nav_files/drive_metadata.hpp"
#include "ldvrig/rig/nav_files/nav_outputs.hpp"
#include "progress_bar.hpp"

namespace ldvrig::app {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

nav::NavRunOptions run_options(const rig::DriveInfo& info, std::optional<double> static_s) {
  nav::NavRunOptions o;
  o.static_s = static_s.value_or(info.static_s);
  o.imu_rate_hz = info.imu_rate_hz;
  o.gnss_antenna_b = info.gnss_antenna_b;
  if (info.imu) {
    o.alignment.imu = *info.imu;
  } else {
    fmt::print(stderr, "NOTE: drive.json gives no imu specification (imu.gyro_bias_deg_h, ...): the paper's navigation-grade IMU "
                       "({} deg/h, {} ug) is assumed for the alignment's and the filter's priors\n",
               o.alignment.imu.gyro_bias_deg_h, o.alignment.imu.accel_bias_ug);
  }
  return o;
}

nav::CalibrationOptions filter_options_for(const rig::DriveInfo& info, const nav::NavRunOptions& run, nav::CalibrationOptions filter) {
  filter.theta_d = info.theta_d;
  filter.ldv_rate_hz = info.ldv_rate_hz;
  filter.odometer_rate_hz = info.odometer_rate_hz;
  filter.gnss_antenna_b = info.gnss_antenna_b;
  filter.no_slip_point_b = info.no_slip_point_b;
  filter.imu = run.alignment.imu;
  return filter;
}

nlohmann::json finish_nav_output(nlohmann::json j, const nav::NavRunResult& r, const std::filesystem::path& out) {
  const std::filesystem::path csv = rig::series_path_for(out);
  j["series_csv"] = csv.filename().string();
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  rig::write_error_series(csv, r.series);
  rig::write_json_file(out, j);
  return j;
}

void print_nav_summary(const char* what, const nlohmann::json& j, const std::filesystem::path& out) {
  fmt::print("{}: max horizontal error {:.2f} m, max altitude error {:.2f} m (against DGPS) over {:.1f} km",
             what, j["max_horizontal_error_m"].get<double>(), j["max_altitude_error_m"].get<double>(),
             j["distance_m"].get<double>() / 1000.0);
  if (j.contains("max_horizontal_error_truth_m"))
    fmt::print("; against truth {:.2f} m, {:.2f} m", j["max_horizontal_error_truth_m"].get<double>(),
               j["max_altitude_error_truth_m"].get<double>());
  fmt::print("\n  wrote {} and {}\n", out.string(), j["series_csv"].get<std::string>());
  print_run_notes(j);
}

void print_run_notes(const nlohmann::json& run) {
  if (const nlohmann::json& moved = run["alignment"]["motion_t_s"]; !moved.is_null())
    fmt::print(stderr, "NOTE: the vehicle moved at {:.2f} s, within the static period: the alignment ended there\n", moved.get<double>());
  const nlohmann::json& gaps = run["imu_gaps"];
  const auto count = gaps["gaps"].get<std::size_t>();
  if (count == 0) return;
  fmt::print(stderr, "NOTE: the IMU data have {} gap(s) beyond 1.5 intervals of {:g} s ({:.3f} s in all, the longest {:.3f} s), "
                     "bridged with interpolated increments; {} longer than {:g} s ended a segment\n",
             count, gaps["nominal_interval_s"].get<double>(), gaps["total_s"].get<double>(), gaps["longest_s"].get<double>(),
             gaps["long_gaps"].get<std::size_t>(), gaps["max_bridged_s"].get<double>());
}

nav::GnssOutage parse_outage(const std::string& s, const std::string& option) {
  const std::size_t colon = s.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument(s);
    const nav::GnssOutage o{std::stod(s.substr(0, colon)), std::stod(s.substr(colon + 1))};
    if (std::isfinite(o.start_s) && std::isfinite(o.duration_s) && o.start_s >= 0.0 && o.duration_s > 0.0) return o;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(option + " '" + s + "': expected START_S:DURATION_S (seconds of the drive, duration above 0), e.g. 1800:300");
}

nlohmann::json run_ins(const std::filesystem::path& drive, const std::filesystem::path& out, std::optional<double> static_s,
                       const GlobalOptions& global) {
  const rig::DriveInfo info = rig::read_drive_info(drive);
  rig::ProgressBar bar("ins", !global.quiet);
  const nav::NavRunResult r = nav::run_navigation(drive, run_options(info, static_s), nav::pure_ins_navigator(),
                                                  bar.reporter());
  bar.finish();
  nlohmann::json j = rig::nav_run_json(r, drive);
  j["command"] = "ins";
  j["vertical_channel"] = "height and vertical velocity from the truth where the drive has it, else from DGPS";
  return finish_nav_output(j, r, out);
}

// Whose speeds dead reckoning and navigation go by: as asked; else the calibration's sensor;
// else the LDV where the drive has ldv.csv, and the odometer where it has only odo.csv.
nav::VelocitySensor velocity_sensor_for(const std::filesystem::path& drive, std::optional<nav::VelocitySensor> asked,
                                        const std::optional<rig::CalibrationFile>& calib) {
  if (asked) return *asked;
  if (calib) return calib->sensor();
  std::error_code ec;
  if (!std::filesystem::exists(drive / "ldv.csv", ec) && std::filesystem::exists(drive / "odo.csv", ec)) return nav::VelocitySensor::odometer;
  return nav::VelocitySensor::ldv;
}

nlohmann::json run_dr(const std::filesystem::path& drive, const std::optional<std::filesystem::path>& calib,
                      const std::filesystem::path& out, std::optional<double> static_s, const GlobalOptions& global,
                      bool imu_biases, std::optional<nav::VelocitySensor> asked_sensor) {
  const rig::DriveInfo info = rig::read_drive_info(drive);
  std::optional<rig::CalibrationFile> file;
  if (calib) file.emplace(*calib);
  if (imu_biases && !file)
    throw rig::InputError("--imu-biases takes the biases from --calib FILE: give the calib.json of `ldvrig calibrate`");
  const nav::VelocitySensor sensor = velocity_sensor_for(drive, asked_sensor, file);
  const bool odometer = sensor == nav::VelocitySensor::odometer;
  nav::NavRunOptions options = run_options(info, static_s);
  if (imu_biases) options.imu_biases = file->imu_biases();
  nlohmann::json parameters;
  nav::NavigatorFactory navigator;
  nav::DrCounters counters;
  if (odometer) {
    const nav::OdometerInstallation params = file ? file->odometer(info.no_slip_point_b) : nav::OdometerInstallation{{}, info.no_slip_point_b};
    parameters = rig::odometer_calibration_json(params.errors);
    navigator = nav::odometer_dead_reckoning_navigator(drive, params, &counters);
  } else {
    nav::LdvInstallation params;
    params.theta_d = info.theta_d;
    if (file) params = file->ldv(info.theta_d);
    params.no_slip_point_b = info.no_slip_point_b;
    parameters = rig::calibration_json(params.errors);
    parameters["lever_arm_m"] = rig::vec3_json(params.lever_arm_b);
    parameters["delay_s"] = params.delay_s;
    parameters["theta_d_deg"] = info.theta_d / kDeg;
    navigator = nav::dead_reckoning_navigator(drive, params, &counters);
  }
  const std::string csv = odometer ? "odo.csv" : "ldv.csv";
  std::error_code ec;
  if (!std::filesystem::exists(drive / csv, ec))
    throw rig::InputError(fmt::format("{}: no such file: dead reckoning with the {} needs its speeds{}", (drive / csv).string(),
                                      odometer ? "odometer" : "LDV",
                                      odometer ? "" : " (a drive with only a wheel speed: --velocity-sensor odometer)"));
  rig::ProgressBar bar("dr", !global.quiet);
  const nav::NavRunResult r = nav::run_navigation(drive, options, navigator, bar.reporter());
  bar.finish();
  if (counters.samples <= counters.invalid)
    throw rig::InputError(fmt::format("{}: no valid {} sample after the alignment ({} read): dead reckoning has no speed to go by",
                                      (drive / csv).string(), odometer ? "odometer" : "LDV", counters.samples));
  nlohmann::json j = rig::nav_run_json(r, drive);
  j["command"] = "dr";
  j["velocity_sensor"] = nav::sensor_name(sensor);
  const std::string name = odometer ? "odometer" : "ldv";
  j[name] = parameters;
  j[name]["source"] = calib ? std::filesystem::absolute(*calib).string() : std::string(odometer ? "nominal: no scale error, no misalignment" : "design values");
  if (options.imu_biases) {
    j["imu_biases"] = rig::imu_biases_json(*options.imu_biases);
    j["imu_biases"]["source"] = std::filesystem::absolute(*calib).string();
  } else {
    j["imu_biases"] = "none: the alignment's own estimates";
  }
  j[name + "_samples"] = counters.samples;
  j[name + "_invalid_samples"] = counters.invalid;
  return finish_nav_output(j, r, out);
}

void add_velocity_sensor_option(CLI::App* cmd, std::optional<nav::VelocitySensor>& sensor) {
  cmd->add_option("--velocity-sensor", sensor,
                  "Whose speeds: ldv (ldv.csv) or odometer (odo.csv, a wheel-speed sensor). Default: --calib's sensor, else\n"
                  "the LDV where the drive has ldv.csv, else the odometer")
      ->transform(CLI::CheckedTransformer(velocity_sensor_names()));
}

const std::map<std::string, nav::VelocitySensor>& velocity_sensor_names() {
  static const std::map<std::string, nav::VelocitySensor> names{{std::string(nav::sensor_name(nav::VelocitySensor::ldv)), nav::VelocitySensor::ldv},
                                                                {std::string(nav::sensor_name(nav::VelocitySensor::odometer)), nav::VelocitySensor::odometer}};
  return names;
}

void add_odometer_model_options(CLI::App* cmd, nav::CalibrationOptions& filter) {
  const std::string g = "Odometer model (with --velocity-sensor odometer)";
  cmd->add_option("--odometer-noise-mps", filter.odometer_noise_mps,
                  "The odometer's white speed noise per sample (a speed in steps of 1 km/h: 0.08)")
      ->group(g)->capture_default_str()->check(finite_in(0.0, 10.0));
  cmd->add_option("--odometer-model-mps-rthz", filter.odometer_model_mps_rthz,
                  "What the odometer's model misses across the ground (slip, a late speed), as velocity white noise")
      ->group(g)->capture_default_str()->check(finite_in(0.0, 10.0));
  cmd->add_option("--odometer-vertical-mps-rthz", filter.odometer_vertical_mps_rthz,
                  "What it misses upwards (the body pitching over the road), as velocity white noise")
      ->group(g)->capture_default_str()->check(finite_in(0.0, 10.0));
  cmd->add_option("--odometer-pitch-rw-deg-rth", filter.odometer_pitch_rw_deg_rth,
                  "How fast the odometer's pitch over the road may wander (the load changing), as a random walk")
      ->group(g)->capture_default_str()->check(finite_in(0.0, 10.0));
}

void add_drive_options(CLI::App* cmd, std::filesystem::path& drive, std::filesystem::path& out,
                       std::optional<double>& static_s, const std::string& out_help) {
  cmd->add_option("drive", drive, "Drive folder")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", out, out_help)->capture_default_str();
  cmd->add_option("--static-s", static_s, "Alignment period, from the first IMU sample (default: drive.json's static_s, else 780)")->check(kFinitePositive);
}

void add_ins_command(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::filesystem::path drive, out = "ins.json";
    std::optional<double> static_s;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "ins",
      "Static alignment, then pure inertial navigation over a drive (paper Fig. 5).\n"
      "Writes OUT (JSON: max_horizontal_error_m against DGPS, max_horizontal_error_truth_m with truth)\n"
      "and OUT's error time series as <stem>_errors.csv beside it.");
  add_drive_options(cmd, a->drive, a->out, a->static_s, "JSON summary to write");
  cmd->callback([a, &global] { print_nav_summary("ins", run_ins(a->drive, a->out, a->static_s, global), a->out); });
}

void add_dr_command(CLI::App& app, const GlobalOptions& global) {
  struct Args {
    std::filesystem::path drive, out = "dr.json";
    std::optional<std::filesystem::path> calib;
    std::optional<double> static_s;
    bool imu_biases = false;
    std::optional<nav::VelocitySensor> sensor;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "dr",
      "Dead reckoning from the gyros and the 2D LDV (or a wheel-speed sensor), with height, no GNSS (paper\n"
      "Figs. 7 and 10). Without --calib the LDV's design values (the odometer's nominal ones); with it the\n"
      "calibrated parameters. Writes OUT (JSON:\n"
      "max_horizontal_error_m, max_altitude_error_m, distance_m, and the same with _truth appended where\n"
      "the drive has truth) and its error time series as <stem>_errors.csv beside it.");
  add_drive_options(cmd, a->drive, a->out, a->static_s, "JSON summary to write");
  CLI::Option* calib = cmd->add_option("--calib", a->calib, "calib.json of `ldvrig calibrate` (the LDV's, or with sensor odometer the odometer's)")
                           ->check(CLI::ExistingFile);
  add_velocity_sensor_option(cmd, a->sensor);
  cmd->add_flag("--imu-biases", a->imu_biases,
                "Take the IMU's gyro and accelerometer biases that --calib's calibration estimated out of every sample, "
                "before the alignment and the dead reckoning (for the drive they were estimated on, or a later one of the "
                "same IMU): the alignment's heading and tilt then no longer carry them")
      ->needs(calib);
  cmd->callback([a, &global] {
    print_nav_summary("dr", run_dr(a->drive, a->calib, a->out, a->static_s, global, a->imu_biases, a->sensor), a->out);
  });
}

}  // namespace ldvrig::app
