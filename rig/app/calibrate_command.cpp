// ldvrig calibrate: the DGPS-aided Kalman calibration of the 2D LDV over a drive.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "commands.hpp"
#include "field_checks.hpp"
#include "finite_checks.hpp"
#include "ldvrig/nav/velocity_aided/ldv_calibration.hpp"
#include "ldvrig/rig/files/json_file.hpp"
#include "ldvrig/rig/files/whole_file.hpp"
#include "ldvrig/rig/nav_files/drive_metadata.hpp"
#include "ldvrig/rig/nav_files/nav_outputs.hpp"
#include "ldvrig/rig/procedures/test_run.hpp"
#include "progress_bar.hpp"

namespace ldvrig::app {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kUg = 1e-6 * 9.80665;

struct CalibrateArgs {
  std::filesystem::path drive, out = "calib.json";
  std::optional<double> static_s;
  std::optional<std::string> serial;  // the LDV's; else drive.json's ldv.serial
  nav::CalibrationOptions filter;
  // 0.002 deg of phi_mz is 0.7 m across 20 km; 0.005 deg of dtheta is 0.2 m of height per 20 km.
  double warn_phi_mz_deg = 0.002;
  double warn_dtheta_deg = 0.005;
  // The odometer's: 0.05 deg of heading is 17 m across 20 km; 0.1 % of scale is 20 m.
  double warn_odometer_angle_deg = 0.05;
  double warn_odometer_scale = 0.001;
};

std::filesystem::path convergence_path_for(const std::filesystem::path& json) {
  std::filesystem::path p = json;
  p.replace_filename(json.stem().string() + "_convergence.csv");
  return p;
}

void write_convergence(const std::filesystem::path& csv, const std::vector<nav::CalibrationEpoch>& series) {
  if (!series.empty() && series.front().odometer) {
    rig::write_file_whole(csv, [&](std::FILE* out) {
      fmt::print(out, "t,scale,pitch_misalignment_deg,heading_misalignment_deg,sigma_scale,sigma_pitch_misalignment_deg,"
                      "sigma_heading_misalignment_deg,nis,rows,accepted\n");
      for (const nav::CalibrationEpoch& e : series) {
        const nav::OdometerEstimate& o = *e.odometer;
        fmt::print(out, "{:.3f},{:.6e},{:.6f},{:.6f},{:.3e},{:.6f},{:.6f},{:.3f},{},{}\n", e.t, o.errors.scale, o.errors.pitch / kDeg,
                   o.errors.heading / kDeg, o.sigma.x(), o.sigma.y() / kDeg, o.sigma.z() / kDeg, e.nis, e.rows, e.accepted ? 1 : 0);
      }
    });
    return;
  }
  rig::write_file_whole(csv, [&](std::FILE* out) {
    fmt::print(out, "t,phi_mz_deg,dtheta1_deg,dtheta2_deg,sigma_phi_mz_deg,sigma_dtheta1_deg,sigma_dtheta2_deg,scale,nis,rows,accepted\n");
    for (const nav::CalibrationEpoch& e : series)
      fmt::print(out, "{:.3f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.3e},{:.3f},{},{}\n", e.t, e.ldv.phi_mz / kDeg,
                 e.ldv.dtheta1 / kDeg, e.ldv.dtheta2 / kDeg, e.sigma_ldv.x() / kDeg, e.sigma_ldv.y() / kDeg,
                 e.sigma_ldv.z() / kDeg, e.ldv.scale, e.nis, e.rows, e.accepted ? 1 : 0);
  });
}

// The LDV's angles: a sigma that has not come down says which maneuvers the drive lacked.
template <class Check>
void ldv_warnings(const nav::CalibrationResult& r, const CalibrateArgs& a, const Check& check) {
  check("phi_mz", r.sigma_ldv.x(), a.warn_phi_mz_deg,
        fmt::format("the heading misalignment separates from the INS heading error only when the vehicle turns and "
                    "changes speed, and this drive turned {:.0f} deg and changed speed by {:.0f} m/s in all: drive a "
                    "route with turns, stops and starts",
                    r.turned_deg, r.speed_changes_mps));
  const std::string incl =
      a.filter.estimate_scale
          ? std::string("with the scale factor estimated, dtheta_1 + dtheta_2 and the scale both stretch the forward "
                        "speed and part only through the vertical velocity: drive grades up and down, or leave the "
                        "scale out")
          : fmt::format("the inclinations show in the forward and vertical speed, and the vertical part separates from "
                        "the INS's tilt (which the accelerometer biases mask) only when the heading changes; this drive "
                        "turned {:.0f} deg: drive longer, at speed, with turns",
                        r.turned_deg);
  check("dtheta1", r.sigma_ldv.y(), a.warn_dtheta_deg, incl);
  check("dtheta2", r.sigma_ldv.z(), a.warn_dtheta_deg, incl);
}

// What any sensor's calibration may show: a track the gate refused, correlated DGPS noise, restarts.
nlohmann::json common_warnings(const nav::CalibrationResult& r, const CalibrateArgs& a, nlohmann::json w) {
  // A model that fits the LDV leaves the gate almost nothing to refuse (1 in 10,000 by design).
  if (r.ldv_rows_rejected * 100 > r.updates)
    w.push_back(a.filter.sensor == nav::VelocitySensor::odometer
                    ? fmt::format("the odometer's track disagreed with the DGPS beyond the gate in {} of {} updates (made "
                                  "without it): the wheels slip, or the speed is late or coarse; is odo.csv the speed over "
                                  "the ground along the vehicle, in m/s, at its own time?",
                                  r.ldv_rows_rejected, r.updates)
                    : fmt::format("the LDV's track disagreed with the DGPS beyond the gate in {} of {} updates (made without "
                                  "it): the LDV does something the model leaves out; a lever arm or an output delay? try "
                                  "--lever-arm --delay",
                                  r.ldv_rows_rejected, r.updates));
  // White noise that the filter models leaves white innovations; correlated DGPS noise does not,
  // and the sigmas would be too small.
  if (r.innovation_pairs >= 30 && r.innovation_autocorrelation > a.filter.max_innovation_autocorrelation) {
    const double tau = -a.filter.update_interval_s / std::log(std::clamp(r.innovation_autocorrelation, 1e-6, 0.999999));
    w.push_back(fmt::format("the DGPS fixes' innovations are correlated from one update to the next ({:.2f} over {} pairs, "
                            "above {:.2f}): the DGPS's noise is not the {} noise the filter assumes, and the sigmas are too "
                            "small; give --gnss-correlation-s (the innovations suggest about {:.0f} s)",
                            r.innovation_autocorrelation, r.innovation_pairs, a.filter.max_innovation_autocorrelation,
                            a.filter.gnss_correlation_s > 0.0 ? fmt::format("Gauss-Markov ({:g} s)", a.filter.gnss_correlation_s)
                                                              : std::string("white"),
                            tau));
  }
  if (r.restarts > 0)
    w.push_back(fmt::format("the filter lost the DGPS {} times (every fix refused for 10 s) and restarted from a fix: "
                            "its errors outgrew its model; nothing it estimated can be trusted",
                            r.restarts));
  return w;
}

// A parameter whose sigma has not come down is not a calibration: say so, and say why.
nlohmann::json observability_warnings(const nav::CalibrationResult& r, const CalibrateArgs& a) {
  nlohmann::json w = nlohmann::json::array();
  const auto check = [&](const char* name, double sigma, double limit_deg, const std::string& needs) {
    if (sigma > limit_deg * kDeg)
      w.push_back(fmt::format("{} not calibrated: its sigma {:.4f} deg is above {:.4f} deg; {}", name, sigma / kDeg,
                              limit_deg, needs));
  };
  if (r.odometer) {
    const nav::Vec3& s = r.odometer->sigma;
    if (s.x() > a.warn_odometer_scale)
      w.push_back(fmt::format("the odometer's scale not calibrated: its sigma {:.2e} is above {:.2e}; it shows in the "
                              "distance driven against the DGPS's: drive farther, at speed",
                              s.x(), a.warn_odometer_scale));
    check("the odometer's pitch misalignment", s.y(), a.warn_odometer_angle_deg,
          "it shows in the height change along the road against the DGPS's: drive grades up and down, at speed");
    check("the odometer's heading misalignment", s.z(), a.warn_odometer_angle_deg,
          fmt::format("it separates from the INS heading error only when the vehicle turns and changes speed, and this "
                      "drive turned {:.0f} deg and changed speed by {:.0f} m/s in all: drive a route with turns, stops and starts",
                      r.turned_deg, r.speed_changes_mps));
  } else
    ldv_warnings(r, a, check);
  return common_warnings(r, a, std::move(w));
}

// The LDV's calibration: its angles (and the optional states); with the smoother, the smoothed
// estimate, the forward filter's kept beside it (r then holds the smoothed one).
nlohmann::json ldv_estimate_json(nav::CalibrationResult& r, const nav::CalibrationOptions& fo) {
  const auto estimate_json = [&](const nav::LdvEstimate& e) {
    nlohmann::json x = rig::calibration_json(e.ldv);
    x["sigma_phi_mz_deg"] = e.sigma_ldv.x() / kDeg;
    x["sigma_dtheta1_deg"] = e.sigma_ldv.y() / kDeg;
    x["sigma_dtheta2_deg"] = e.sigma_ldv.z() / kDeg;
    if (fo.estimate_scale) x["sigma_scale"] = e.sigma_scale;
    return x;
  };
  const nav::LdvEstimate forward{r.ldv, r.sigma_ldv, r.sigma_scale};
  nlohmann::json j = estimate_json(r.smoothed.value_or(forward));
  j["estimator"] = r.smoothed ? "forward filter and backward RTS smoother" : "forward filter";
  if (r.smoothed) {
    j["forward_filter"] = estimate_json(forward);
    r.ldv = r.smoothed->ldv;
    r.sigma_ldv = r.smoothed->sigma_ldv;
    r.sigma_scale = r.smoothed->sigma_scale;
  }
  if (fo.estimate_lever_arm) {
    j["lever_arm_m"] = rig::vec3_json(r.lever_arm_b);
    j["sigma_lever_arm_m"] = rig::vec3_json(r.sigma_lever_arm);
  }
  if (fo.estimate_delay) {
    j["delay_s"] = r.delay_s;
    j["sigma_delay_s"] = r.sigma_delay_s;
  }
  return j;
}

// The odometer's calibration: its scale and misalignments, smoothed where the smoother ran.
nlohmann::json odometer_estimate_json(nav::CalibrationResult& r) {
  const auto estimate_json = [](const nav::OdometerEstimate& e) {
    nlohmann::json x = rig::odometer_calibration_json(e.errors);
    x["sigma_scale"] = e.sigma.x();
    x["sigma_pitch_misalignment_deg"] = e.sigma.y() / kDeg;
    x["sigma_heading_misalignment_deg"] = e.sigma.z() / kDeg;
    return x;
  };
  nlohmann::json j = {{"sensor", "odometer"}, {"odometer", estimate_json(r.odometer_smoothed.value_or(*r.odometer))}};
  j["estimator"] = r.odometer_smoothed ? "forward filter and backward RTS smoother" : "forward filter";
  if (r.odometer_smoothed) {
    j["forward_filter"] = {{"odometer", estimate_json(*r.odometer)}};
    r.odometer = r.odometer_smoothed;
  }
  return j;
}

// The LDV's own options mean nothing for an odometer: refused rather than ignored.
void refuse_ldv_options(const CalibrateArgs& a) {
  const nav::CalibrationOptions& f = a.filter;
  const std::pair<bool, const char*> ldv_only[] = {
      {f.estimate_scale, "--scale (the odometer's scale is always estimated)"},
      {f.estimate_lever_arm, "--lever-arm"},
      {f.estimate_delay, "--delay"},
      {a.serial.has_value(), "--serial (the LDV's serial)"}};
  for (const auto& [given, name] : ldv_only)
    if (given) throw rig::InputError(fmt::format("{} is an LDV calibration's option, and --velocity-sensor is odometer", name));
}

nlohmann::json calibrate(const CalibrateArgs& a, const GlobalOptions& global) {
  const rig::DriveInfo info = rig::read_drive_info(a.drive);
  if (a.serial && info.ldv_serial && *a.serial != *info.ldv_serial)
    throw rig::InputError(fmt::format("--serial {}: {} says the drive was recorded by LDV {} (ldv.serial)", *a.serial,
                                      (a.drive / "drive.json").string(), *info.ldv_serial));
  const bool odometer = a.filter.sensor == nav::VelocitySensor::odometer;
  if (odometer) refuse_ldv_options(a);
  // The serial is the LDV's: an odometer's calibration is the vehicle's.
  const std::optional<std::string> serial = odometer ? std::nullopt : a.serial ? a.serial : info.ldv_serial;
  const nav::NavRunOptions run = run_options(info, a.static_s);
  const nav::CalibrationOptions fo = filter_options_for(info, run, a.filter);
  auto result = std::make_shared<nav::CalibrationResult>();
  rig::ProgressBar bar("calibrate", !global.quiet);
  const nav::NavRunResult nr = nav::run_navigation(a.drive, run, nav::ldv_calibration_navigator(a.drive, fo, result),
                                                   bar.reporter());
  bar.finish();
  nav::CalibrationResult& r = *result;

  nlohmann::json j = r.odometer ? odometer_estimate_json(r) : ldv_estimate_json(r, fo);
  j.update(rig::calibration_format_json());
  if (fo.estimate_antenna) {
    j["gnss_antenna_m"] = rig::vec3_json(r.gnss_antenna_b);
    j["sigma_gnss_antenna_m"] = rig::vec3_json(r.sigma_gnss_antenna);
  }
  j["gyro_bias_deg_h"] = rig::vec3_json(r.gyro_bias, 3600.0 / kDeg);
  j["sigma_gyro_bias_deg_h"] = rig::vec3_json(r.sigma_gyro_bias, 3600.0 / kDeg);
  j["accel_bias_ug"] = rig::vec3_json(r.accel_bias, 1.0 / kUg);
  j["sigma_accel_bias_ug"] = {r.sigma_accel_bias.x() / kUg, r.sigma_accel_bias.y() / kUg};
  j["updates"] = r.updates;
  j["rejected_fixes"] = r.rejected_fixes;
  j["ldv_rows_skipped"] = r.ldv_rows_skipped;
  j["ldv_rows_rejected"] = r.ldv_rows_rejected;
  j["restarts"] = r.restarts;
  j["innovation_autocorrelation"] = r.innovation_autocorrelation;
  j["outage_restarts"] = r.outage_restarts;
  j["maneuvers"] = {{"turned_deg", r.turned_deg}, {"speed_changes_mps", r.speed_changes_mps}};
  j["options"] = {{"smoother", fo.smoother},
                  {"estimate_scale", fo.estimate_scale},
                  {"estimate_lever_arm", fo.estimate_lever_arm},
                  {"estimate_delay", fo.estimate_delay},
                  {"estimate_antenna", fo.estimate_antenna},
                  {"gnss_antenna_m", rig::vec3_json(fo.gnss_antenna_b)},
                  {"no_slip_point_m", rig::vec3_json(fo.no_slip_point_b)},
                  {"update_interval_s", fo.update_interval_s},
                  {"gnss_latency_s", fo.gnss_latency_s},
                  {"gnss_correlation_s", fo.gnss_correlation_s},
                  {"gate_sigma", fo.gate_sigma},
                  {"static_s", run.static_s},
                  {"theta_d_deg", fo.theta_d / kDeg},
                  {"velocity_sensor", nav::sensor_name(fo.sensor)},
                  {"ldv_rate_hz", fo.ldv_rate_hz},
                  {"odometer_rate_hz", fo.odometer_rate_hz},
                  {"odometer_noise_mps", fo.odometer_noise_mps},
                  {"odometer_model_mps_rthz", fo.odometer_model_mps_rthz},
                  {"odometer_vertical_mps_rthz", fo.odometer_vertical_mps_rthz},
                  {"odometer_pitch_rw_deg_rth", fo.odometer_pitch_rw_deg_rth}};
  const nlohmann::json warnings = observability_warnings(r, a);
  j["warnings"] = warnings;
  j["calibrated"] = warnings.empty();
  j["software"] = rig::software_json();
  j["drive"] = std::filesystem::absolute(a.drive).string();
  // Whose calibration this is: a checkout refuses it on any other LDV.
  j["provenance"] = {{"procedure", "calibrate"}, {"dut_serial", serial ? nlohmann::json(*serial) : nlohmann::json(nullptr)},
                     {"date", rig::utc_now()}};
  nlohmann::json ins = rig::nav_run_json(nr, a.drive);
  ins.erase("software");
  ins.erase("drive");
  j["navigation"] = ins;
  // Never a calibration file of nulls that says calibrated: every number is finite, and the filter
  // updated at least once, or nothing is written.
  if (r.ldv_updates == 0)
    throw rig::InputError(fmt::format("{}: the filter made no update with the {}'s speeds ({} DGPS updates, none with enough valid "
                                      "samples between them): nothing of the {} was calibrated",
                                      (a.drive / (odometer ? "odo.csv" : "ldv.csv")).string(), odometer ? "odometer" : "LDV",
                                      r.updates, odometer ? "odometer" : "LDV"));
  if (const auto bad = rig::first_non_finite(j))
    throw rig::InputError(a.drive.string() + ": the calibration came out non-finite at '" + *bad +
                          "': the drive's data are out of range; nothing was written");
  const std::filesystem::path csv = convergence_path_for(a.out);
  j["convergence_csv"] = csv.filename().string();
  if (a.out.has_parent_path()) std::filesystem::create_directories(a.out.parent_path());
  write_convergence(csv, r.series);
  rig::write_json_file(a.out, j);

  if (r.odometer)
    fmt::print("calibrate: odometer scale {:.2e} +- {:.2e}, pitch misalignment {:.4f} +- {:.4f} deg, heading misalignment "
               "{:.4f} +- {:.4f} deg",
               r.odometer->errors.scale, r.odometer->sigma.x(), r.odometer->errors.pitch / kDeg, r.odometer->sigma.y() / kDeg,
               r.odometer->errors.heading / kDeg, r.odometer->sigma.z() / kDeg);
  else
    fmt::print("calibrate: phi_mz {:.5f} +- {:.5f} deg, dtheta1 {:.5f} +- {:.5f} deg, dtheta2 {:.5f} +- {:.5f} deg",
               r.ldv.phi_mz / kDeg, r.sigma_ldv.x() / kDeg, r.ldv.dtheta1 / kDeg, r.sigma_ldv.y() / kDeg,
               r.ldv.dtheta2 / kDeg, r.sigma_ldv.z() / kDeg);
  if (fo.estimate_scale) fmt::print(", scale {:.2e} +- {:.2e}", r.ldv.scale, r.sigma_scale);
  fmt::print("\n  {} updates, {} DGPS fixes rejected; wrote {} and {}\n", r.updates, r.rejected_fixes, a.out.string(),
             csv.filename().string());
  if (!serial && !odometer)
    fmt::print("  {} names no LDV (give --serial, or ldv.serial in drive.json): a checkout refuses it unless told whose it is\n",
               a.out.string());
  print_run_notes(j["navigation"]);
  for (const auto& w : warnings) fmt::print(stderr, "WARNING: {}\n", w.get<std::string>());
  return j;
}

}  // namespace

nlohmann::json run_calibration(const std::filesystem::path& drive, const std::filesystem::path& out,
                               std::optional<double> static_s, const GlobalOptions& global, nav::VelocitySensor sensor) {
  CalibrateArgs a;
  a.drive = drive;
  a.out = out;
  a.static_s = static_s;
  a.filter.sensor = sensor;
  return calibrate(a, global);
}

void add_calibrate_command(CLI::App& app, const GlobalOptions& global) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "DGPS-aided Kalman calibration of the 2D LDV (paper sections 3 and 4): estimates phi_mz, dtheta1, dtheta2\n"
      "(and optionally a scale factor, the lever arm, the output delay) over a drive; or, with --velocity-sensor\n"
      "odometer, a wheel-speed sensor's scale and its pitch and heading misalignments. Writes OUT (calib.json:\n"
      "phi_mz_deg, dtheta1_deg, dtheta2_deg, sigma_*_deg, biases, options, rejected_fixes, warnings) and the\n"
      "convergence series (paper Fig. 8) as <stem>_convergence.csv beside it; `ldvrig dr DIR --calib OUT` then\n"
      "gives the paper's Fig. 10.");
  add_drive_options(cmd, a->drive, a->out, a->static_s, "calib.json to write");
  cmd->add_option("--serial", a->serial, "The LDV that recorded the drive, for calib.json's provenance.dut_serial (default: drive.json's\n"
                                         "ldv.serial); a checkout uses the calibration on that LDV only")
      ->check(kSerialField);
  cmd->add_option("--velocity-sensor", a->filter.sensor,
                  "Whose calibration: ldv (ldv.csv: phi_mz, dtheta1, dtheta2) or odometer (odo.csv, a wheel-speed sensor:\n"
                  "its scale factor and its pitch and heading misalignments, with the non-holonomic constraints)")
      ->transform(CLI::CheckedTransformer(velocity_sensor_names()))
      ->default_str("ldv");
  add_odometer_model_options(cmd, a->filter);
  cmd->add_flag("--smoother,!--no-smoother", a->filter.smoother, "Backward Rauch-Tung-Striebel pass: the parameters as the whole drive sees them")->capture_default_str();
  cmd->add_flag("--scale,!--no-scale", a->filter.estimate_scale, "Estimate a common LDV scale factor")->capture_default_str();
  cmd->add_flag("--lever-arm,!--no-lever-arm", a->filter.estimate_lever_arm, "Estimate the IMU-to-LDV lever arm")->capture_default_str();
  cmd->add_flag("--delay,!--no-delay", a->filter.estimate_delay, "Estimate the LDV output delay")->capture_default_str();
  cmd->add_flag("--antenna,!--no-antenna", a->filter.estimate_antenna,
                "Estimate the GNSS antenna's lever arm (starting from drive.json's gnss.antenna_m)")->capture_default_str();
  cmd->add_option("--gnss-latency-s", a->filter.gnss_latency_s, "How late the receiver tags its fixes: a fix tagged t holds the position of t minus this")
      ->capture_default_str()->check(finite_in(0.0, 1.0));
  cmd->add_option("--gnss-correlation-s", a->filter.gnss_correlation_s,
                  "The DGPS noise's time constant, as a Gauss-Markov process of the fixes' sigma (0: white)")
      ->capture_default_str()->check(finite_in(0.0, 3600.0));
  cmd->add_option("--gate-sigma", a->filter.gate_sigma, "Innovation gate, as a normal sigma turned into a chi-square quantile")->capture_default_str()->check(kFinitePositive);
  cmd->add_option("--warn-phi-mz-deg", a->warn_phi_mz_deg, "Warn that phi_mz is not calibrated above this sigma")->capture_default_str()->check(kFinitePositive);
  cmd->add_option("--warn-odometer-angle-deg", a->warn_odometer_angle_deg, "Warn that an odometer misalignment is not calibrated above this sigma")
      ->capture_default_str()->check(kFinitePositive);
  cmd->add_option("--warn-odometer-scale", a->warn_odometer_scale, "Warn that the odometer's scale is not calibrated above this sigma")
      ->capture_default_str()->check(kFinitePositive);
  cmd->add_option("--warn-dtheta-deg", a->warn_dtheta_deg, "Warn that dtheta1 or dtheta2 is not calibrated above this sigma")->capture_default_str()->check(kFinitePositive);
  cmd->callback([a, &global] { calibrate(*a, global); });
}

}  // namespace ldvrig::app
