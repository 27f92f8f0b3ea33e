// ldvrig paper: the paper's experiment, reproduced on a simulated drive, with its figures.
#include <fmt/format.h>

#include "commands.hpp"
#include "finite_checks.hpp"
#include "ldvrig/rig/nav_files/drive_metadata.hpp"
#include "ldvrig/rig/files/json_file.hpp"

namespace ldvrig::app {

namespace {

struct PaperArgs {
  std::uint64_t seed = 1;
  std::string scenario = "paper";
  std::filesystem::path out = "paper-run";
  bool floor = false;
  std::optional<double> arw_deg_rth;
};

double num(const nlohmann::json& j, const char* key) { return j.at(key).get<double>(); }

void run_paper(const PaperArgs& a, const GlobalOptions& global) {
  nav::ScenarioConfig c = nav::scenario_defaults(a.scenario);
  c.seed = a.seed;
  if (a.arw_deg_rth) c.imu.arw_deg_rth = *a.arw_deg_rth;
  const std::filesystem::path drive = a.out / "drive";
  const nlohmann::json meta = run_sim_drive(c, drive, global);

  const nlohmann::json ins = run_ins(drive, a.out / "ins.json", std::nullopt, global);
  const nlohmann::json dr_design = run_dr(drive, std::nullopt, a.out / "dr_design.json", std::nullopt, global);
  const std::filesystem::path calib_true = a.out / "calib_true.json";
  const nlohmann::json calibration_truth = rig::calibration_json(c.ldv.truth);
  rig::write_json_file(calib_true, calibration_truth);
  const nlohmann::json dr_true = run_dr(drive, calib_true, a.out / "dr_true.json", std::nullopt, global);
  const std::filesystem::path calib = a.out / "calib.json";
  const nlohmann::json cal = run_calibration(drive, calib, std::nullopt, global);
  const nlohmann::json dr_cal = run_dr(drive, calib, a.out / "dr_calibrated.json", std::nullopt, global);
  const nlohmann::json dr_cal_biases = run_dr(drive, calib, a.out / "dr_calibrated_imu_biases.json", std::nullopt, global, true);
  // The same with the wheel-speed sensor in the LDV's place (its truth: the drive's end).
  const std::filesystem::path odometer_true = a.out / "calib_odometer_true.json";
  nlohmann::json odometer_truth = rig::calibration_format_json();
  odometer_truth["sensor"] = "odometer";
  odometer_truth["odometer"] = meta["truth"]["odometer"];
  for (const char* k : {"slip_per_mps2", "noise_mps", "quantum_mps", "pitch_misalignment_start_deg"}) odometer_truth["odometer"].erase(k);
  rig::write_json_file(odometer_true, odometer_truth);
  const auto odometer = nav::VelocitySensor::odometer;
  const nlohmann::json dr_odo_true = run_dr(drive, odometer_true, a.out / "dr_odometer_true.json", std::nullopt, global, false, odometer);
  const std::filesystem::path calib_odo = a.out / "calib_odometer.json";
  const nlohmann::json cal_odo = run_calibration(drive, calib_odo, std::nullopt, global, odometer);
  const nlohmann::json dr_odo = run_dr(drive, calib_odo, a.out / "dr_odometer_calibrated.json", std::nullopt, global, false, odometer);
  const nlohmann::json dr_odo_biases =
      run_dr(drive, calib_odo, a.out / "dr_odometer_calibrated_imu_biases.json", std::nullopt, global, true, odometer);

  std::optional<nlohmann::json> floor_ins, floor_dr;
  if (a.floor) {
    nav::ScenarioConfig f = c;
    nav::make_error_free(f);
    const std::filesystem::path fdrive = a.out / "drive_error_free";
    run_sim_drive(f, fdrive, global);
    floor_ins = run_ins(fdrive, a.out / "floor_ins.json", std::nullopt, global);
    floor_dr = run_dr(fdrive, std::nullopt, a.out / "floor_dr.json", std::nullopt, global);
  }

  const nlohmann::json& route = meta["truth"]["route"];
  fmt::print("\nScenario {}, seed {}: {:.1f} km in {:.2f} h, at most {:.1f} km from the start (paper: 55.6 km, 2.1 h)\n", a.scenario, a.seed,
             route["distance_m"].get<double>() / 1000.0, route["duration_s"].get<double>() / 3600.0, route["max_displacement_m"].get<double>() / 1000.0);
  fmt::print("{:<44} {:>12} {:>12} {:>10}\n", "figure (max over the drive)", "vs DGPS [m]", "vs truth [m]", "paper [m]");
  // Metres with two decimals; the floor's micrometres in scientific notation.
  const auto metres = [](double m) { return m < 0.01 ? fmt::format("{:.1e}", m) : fmt::format("{:.2f}", m); };
  const auto row = [&](const std::string& name, double dgps, double truth, const std::string& paper) {
    fmt::print("{:<44} {:>12} {:>12} {:>10}\n", name, metres(dgps), metres(truth), paper);
  };
  if (floor_ins) {
    row("floor: pure INS, error-free sensors, horiz.", num(*floor_ins, "max_horizontal_error_m"), num(*floor_ins, "max_horizontal_error_truth_m"), "-");
    row("floor: DR, error-free gyros and LDV, horiz.", num(*floor_dr, "max_horizontal_error_m"), num(*floor_dr, "max_horizontal_error_truth_m"), "-");
    row("floor: DR, error-free gyros and LDV, alt.", num(*floor_dr, "max_altitude_error_m"), num(*floor_dr, "max_altitude_error_truth_m"), "-");
  }
  row("pure INS, horizontal (Fig. 5)", num(ins, "max_horizontal_error_m"), num(ins, "max_horizontal_error_truth_m"), "1020");
  row("DR, design values, horizontal (Fig. 7a)", num(dr_design, "max_horizontal_error_m"), num(dr_design, "max_horizontal_error_truth_m"), "236");
  row("DR, design values, altitude (Fig. 7b)", num(dr_design, "max_altitude_error_m"), num(dr_design, "max_altitude_error_truth_m"), "559");
  row("DR, calibrated, horizontal (Fig. 10a)", num(dr_cal, "max_horizontal_error_m"), num(dr_cal, "max_horizontal_error_truth_m"), "5.5");
  row("DR, calibrated, altitude (Fig. 10b)", num(dr_cal, "max_altitude_error_m"), num(dr_cal, "max_altitude_error_truth_m"), "0.36");
  row("DR, calibrated + IMU biases, horizontal", num(dr_cal_biases, "max_horizontal_error_m"), num(dr_cal_biases, "max_horizontal_error_truth_m"), "-");
  row("DR, calibrated + IMU biases, altitude", num(dr_cal_biases, "max_altitude_error_m"), num(dr_cal_biases, "max_altitude_error_truth_m"), "-");
  row("DR, true parameters, horizontal (floor)", num(dr_true, "max_horizontal_error_m"), num(dr_true, "max_horizontal_error_truth_m"), "-");
  row("DR, true parameters, altitude (floor)", num(dr_true, "max_altitude_error_m"), num(dr_true, "max_altitude_error_truth_m"), "-");
  row("odometer DR, calibrated, horizontal", num(dr_odo, "max_horizontal_error_m"), num(dr_odo, "max_horizontal_error_truth_m"), "-");
  row("odometer DR, calibrated, altitude", num(dr_odo, "max_altitude_error_m"), num(dr_odo, "max_altitude_error_truth_m"), "-");
  row("odometer DR, calibrated + IMU biases, horiz.", num(dr_odo_biases, "max_horizontal_error_m"),
      num(dr_odo_biases, "max_horizontal_error_truth_m"), "-");
  row("odometer DR, calibrated + IMU biases, alt.", num(dr_odo_biases, "max_altitude_error_m"), num(dr_odo_biases, "max_altitude_error_truth_m"), "-");
  row("odometer DR, true parameters, horizontal", num(dr_odo_true, "max_horizontal_error_m"), num(dr_odo_true, "max_horizontal_error_truth_m"), "-");
  row("odometer DR, true parameters, altitude", num(dr_odo_true, "max_altitude_error_m"), num(dr_odo_true, "max_altitude_error_truth_m"), "-");
  fmt::print("\n{:<12} {:>14} {:>14} {:>12}   (Fig. 8; the truth is the paper's result)\n", "calibration", "estimate [deg]", "error [deg]", "sigma [deg]");
  for (const char* p : {"phi_mz", "dtheta1", "dtheta2"}) {
    const std::string k = std::string(p) + "_deg";
    const double est = num(cal, k.c_str()), truth = num(calibration_truth, k.c_str());
    fmt::print("{:<12} {:>14.5f} {:>+14.5f} {:>12.5f}\n", p, est, est - truth, num(cal, ("sigma_" + k).c_str()));
  }
  fmt::print("\n{:<28} {:>14} {:>14} {:>12}   (the truth: the drive's end)\n", "odometer calibration", "estimate", "error", "sigma");
  const nlohmann::json& oe = cal_odo["odometer"];
  const nlohmann::json& ot = odometer_truth["odometer"];
  for (const char* k : {"scale", "pitch_misalignment_deg", "heading_misalignment_deg"}) {
    const double est = num(oe, k), truth = num(ot, k);
    fmt::print("{:<28} {:>14.6f} {:>+14.6f} {:>12.6f}\n", k, est, est - truth, num(oe, (std::string("sigma_") + k).c_str()));
  }
  fmt::print("outputs in {}\n", a.out.string());
}

}  // namespace

void add_paper_command(CLI::App& app, const GlobalOptions& global) {
  auto a = std::make_shared<PaperArgs>();
  CLI::App* cmd = app.add_subcommand(
      "paper",
      "Reproduce the paper's experiment on a simulated drive and print its figures: simulate the paper\n"
      "scenario, then pure INS, DR with the design values, the Kalman calibration, DR with the calibrated\n"
      "and with the true LDV parameters. Writes OUT/drive/, OUT/ins.json, OUT/dr_design.json, OUT/calib.json\n"
      "(with _convergence.csv), OUT/dr_calibrated.json, OUT/dr_calibrated_imu_biases.json (the calibration's IMU\n"
      "biases taken out too), OUT/dr_true.json (each DR and INS with _errors.csv); and the same with the drive's\n"
      "odometer: OUT/calib_odometer.json, OUT/dr_odometer_calibrated.json, OUT/dr_odometer_calibrated_imu_biases.json,\n"
      "OUT/dr_odometer_true.json.");
  cmd->add_option("--seed", a->seed, "Random seed")->capture_default_str();
  cmd->add_option("--scenario", a->scenario, "The paper's route, or the same drive along the straighter 'long' road")
      ->check(CLI::IsMember({"paper", "long"}))->capture_default_str();
  cmd->add_option("--out", a->out, "Output folder")->capture_default_str();
  cmd->add_flag("--floor", a->floor, "Also simulate the error-free drive and report the simulator's floor");
  cmd->add_option("--arw-deg-rth", a->arw_deg_rth,
                  "The gyros' angle random walk, which the paper does not give (default 0.0005): Fig. 10 depends on it "
                  "through the alignment's heading (scripts/paper-arw.sh)")
      ->check(kFiniteNonNegative);
  cmd->callback([a, &global] { run_paper(*a, global); });
}

}  // namespace ldvrig::app
