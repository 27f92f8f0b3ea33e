// ldvrig navigate: DGPS/INS/LDV (or odometer) integrated navigation over a drive, bridging DGPS
// outages with the INS and the velocity sensor, each outage scored against the truth (or the DGPS).
#include <fmt/format.h>

#include <numbers>

#include "commands.hpp"
#include "finite_checks.hpp"
#include "ldvrig/nav/velocity_aided/integrated_navigation.hpp"
#include "ldvrig/rig/files/json_file.hpp"
#include "ldvrig/rig/nav_files/nav_outputs.hpp"
#include "progress_bar.hpp"

namespace ldvrig::app {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kOwnGapS = 2.0;  // a run without fixes longer than this is one of the drive's own outages

struct NavigateArgs {
  std::filesystem::path drive, out = "nav.json";
  std::optional<std::filesystem::path> calib;
  std::vector<std::string> outages;
  std::optional<double> static_s;
  double gnss_latency_s = 0.0, gnss_correlation_s = 0.0;
  std::optional<nav::VelocitySensor> sensor;
  nav::CalibrationOptions filter;  // the odometer's model options
};

nlohmann::json outage_json(const nav::OutageScore& s) {
  return {{"start_s", s.outage.start_s},
          {"duration_s", s.outage.duration_s},
          {"distance_m", s.distance_m},
          {"max_horizontal_error_m", s.max_horizontal_error_m},
          {"max_altitude_error_m", s.max_altitude_error_m},
          {"error_pct_distance", s.error_pct_distance},
          {"start_horizontal_error_m", s.start_horizontal_error_m},
          {"end_horizontal_error_m", s.end_horizontal_error_m},
          {"end_error_pct_distance", s.end_error_pct_distance},
          {"against", s.against_truth ? "truth" : "DGPS"},
          {"epochs_compared", s.epochs}};
}

void navigate(const NavigateArgs& a, const GlobalOptions& global) {
  const rig::DriveInfo info = rig::read_drive_info(a.drive);
  const nav::NavRunOptions run = run_options(info, a.static_s);
  nav::CalibrationOptions fo = filter_options_for(info, run, a.filter);
  fo.gnss_latency_s = a.gnss_latency_s;
  fo.gnss_correlation_s = a.gnss_correlation_s;
  std::optional<rig::CalibrationFile> calib;
  if (a.calib) calib.emplace(*a.calib);
  fo.sensor = velocity_sensor_for(a.drive, a.sensor, calib);
  const bool odometer = fo.sensor == nav::VelocitySensor::odometer;
  // Held, not estimated.
  if (calib && odometer) fo.fixed_odometer = calib->odometer(info.no_slip_point_b);
  if (calib && !odometer) fo.fixed_ldv = calib->ldv(info.theta_d);
  const std::filesystem::path samples = a.drive / (odometer ? "odo.csv" : "ldv.csv");
  if (std::error_code ec; !std::filesystem::exists(samples, ec))
    throw rig::InputError(fmt::format("{}: no such file: navigation with the {} needs its speeds", samples.string(), odometer ? "odometer" : "LDV"));

  std::vector<nav::GnssOutage> outages;
  const double static_end = nav::static_period(a.drive, run).end_t;  // on the drive's own clock
  for (const std::string& s : a.outages) {
    const nav::GnssOutage o = parse_outage(s, "--outage");
    if (o.start_s < static_end)
      throw rig::InputError(fmt::format("--outage {}: it starts in the static period (the first {:g} s, the alignment's, to t = {:g} s)", s,
                                        run.static_s, static_end));
    outages.push_back(o);
  }
  const nav::DriveReferences refs = nav::load_references(a.drive);
  for (const nav::GnssOutage& g : nav::gaps_in(refs.gnss, kOwnGapS))
    if (g.start_s >= static_end) outages.push_back(g);

  auto result = std::make_shared<nav::CalibrationResult>();
  rig::ProgressBar bar("navigate", !global.quiet);
  const nav::NavRunResult nr = nav::run_navigation(a.drive, run, nav::integrated_navigator(a.drive, fo, outages, result), bar.reporter());
  bar.finish();

  nlohmann::json j = rig::nav_run_json(nr, a.drive);
  j["command"] = "navigate";
  const std::string name = odometer ? "odometer" : "LDV";
  j["velocity_sensor"] = nav::sensor_name(fo.sensor);
  j["solution"] = fmt::format("DGPS/INS/{}: the calibration filter over the fixes outside the outages; the position is the {}'s track "
                              "(its velocity with the INS's attitude), reset to the filter's estimate at every DGPS update",
                              name, name);
  nlohmann::json parameters;
  if (odometer) {
    parameters = rig::odometer_calibration_json(result->odometer->errors);
    if (!a.calib) {
      parameters["sigma_scale"] = result->odometer->sigma.x();
      parameters["sigma_pitch_misalignment_deg"] = result->odometer->sigma.y() / kDeg;
      parameters["sigma_heading_misalignment_deg"] = result->odometer->sigma.z() / kDeg;
    }
  } else {
    parameters = rig::calibration_json(result->ldv);
    if (!a.calib) {
      parameters["sigma_phi_mz_deg"] = result->sigma_ldv.x() / kDeg;
      parameters["sigma_dtheta1_deg"] = result->sigma_ldv.y() / kDeg;
      parameters["sigma_dtheta2_deg"] = result->sigma_ldv.z() / kDeg;
    }
  }
  parameters["source"] = a.calib ? std::filesystem::absolute(*a.calib).string() : std::string("estimated online");
  j[odometer ? "odometer" : "ldv"] = parameters;
  j["updates"] = result->updates;
  j["rejected_fixes"] = result->rejected_fixes;
  j["outages"] = nlohmann::json::array();
  const std::vector<nav::OutageScore> scores = nav::score_outages(nr, refs, outages);
  for (const nav::OutageScore& s : scores) j["outages"].push_back(outage_json(s));
  j = finish_nav_output(j, nr, a.out);
  print_nav_summary("navigate", j, a.out);
  for (const nav::OutageScore& s : scores)
    fmt::print("  outage {:.0f} s + {:.0f} s: {:.0f} m driven, max error {:.2f} m horizontal ({:.4f} % of the distance), "
               "{:.2f} m at its end ({:.4f} %), {:.2f} m altitude, against {}\n",
               s.outage.start_s, s.outage.duration_s, s.distance_m, s.max_horizontal_error_m, s.error_pct_distance,
               s.end_horizontal_error_m, s.end_error_pct_distance, s.max_altitude_error_m, s.against_truth ? "the truth" : "the DGPS");
}

}  // namespace

void add_navigate_command(CLI::App& app, const GlobalOptions& global) {
  auto a = std::make_shared<NavigateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "navigate",
      "DGPS/INS/LDV (or odometer) integrated navigation over a drive: the calibration filter as the navigator, with\n"
      "the sensor's parameters held at --calib's (else estimated online), bridging each DGPS outage (--outage, and the\n"
      "drive's own gaps in gnss.csv) with the INS and the LDV or the odometer. Writes OUT (JSON: the solution's summary and `outages`: start_s,\n"
      "duration_s, distance_m, max_horizontal_error_m, max_altitude_error_m, error_pct_distance, start_ and\n"
      "end_horizontal_error_m, "
      "end_error_pct_distance, against the truth "
      "where the drive has it, else the DGPS) and its error series as <stem>_errors.csv beside it.");
  add_drive_options(cmd, a->drive, a->out, a->static_s, "nav.json to write");
  cmd->add_option("--calib", a->calib, "calib.json whose parameters to hold (the LDV's from `ldvrig calibrate` or a FAT, or an odometer's)")
      ->check(CLI::ExistingFile);
  add_velocity_sensor_option(cmd, a->sensor);
  add_odometer_model_options(cmd, a->filter);
  cmd->add_option("--gate-sigma", a->filter.gate_sigma, "Innovation gate, as a normal sigma turned into a chi-square quantile")
      ->capture_default_str()->check(kFinitePositive);
  cmd->add_option("--gnss-latency-s", a->gnss_latency_s, "How late the receiver tags its fixes: a fix tagged t holds the position of t minus this")
      ->capture_default_str()->check(finite_in(0.0, 1.0));
  cmd->add_option("--gnss-correlation-s", a->gnss_correlation_s,
                  "The DGPS noise's time constant, as a Gauss-Markov process of the fixes' sigma (0: white)")
      ->capture_default_str()->check(finite_in(0.0, 3600.0));
  cmd->add_option("--outage", a->outages, "A DGPS outage START_S:DURATION_S to simulate (the filter does not see its fixes); repeatable");
  cmd->callback([a, &global] { navigate(*a, global); });
}

}  // namespace ldvrig::app
