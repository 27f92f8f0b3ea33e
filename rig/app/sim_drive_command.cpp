// ldvrig sim-drive: writes a simulated drive folder.
#include <fmt/format.h>
#include <unistd.h>

#include <numbers>

#include "commands.hpp"
#include "finite_checks.hpp"
#include "ldvrig/nav/simulator/drive_simulator.hpp"
#include "ldvrig/rig/files/json_file.hpp"
#include "ldvrig/rig/nav_files/drive_metadata.hpp"
#include "progress_bar.hpp"

namespace ldvrig::app {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// A lever arm's component, m: ten metres is beyond any vehicle's.
const CLI::Validator kLeverArmComponent = finite_in(-10.0, 10.0);

// Every value of a scenario that the command line may override; unset ones keep the scenario's.
struct Overrides {
  std::string scenario = "paper";
  std::uint64_t seed = 1;
  std::filesystem::path out;
  bool error_free = false;
  std::optional<double> lat_deg, lon_deg, height_m, yaw_deg, static_s, speed_scale, imu_hz, imu_substep_hz, truth_hz;
  std::optional<double> phi_mz_deg, dtheta1_deg, dtheta2_deg, ldv_scale, ldv_noise, ldv_dropout, ldv_rate;
  std::optional<std::vector<double>> lever_arm, gnss_antenna, no_slip_point;
  std::optional<double> ldv_delay;
  std::optional<double> odometer_scale, odometer_slip, odometer_noise, odometer_quantum, odometer_rate;
  std::optional<double> gyro_bias, accel_bias, arw, vrw;
  std::optional<double> gnss_sigma_h, gnss_sigma_u, gnss_rate, outlier_fraction, outlier_m, gnss_time_offset, gnss_latency,
      gnss_correlation;
  std::vector<std::string> outages;
  std::optional<double> bounce_m, pitch_osc_deg, load_change_deg;
};

template <class T>
void set_if(const std::optional<T>& v, T& target) {
  if (v) target = *v;
}

nav::ScenarioConfig config_from(const Overrides& o) {
  nav::ScenarioConfig c = nav::scenario_defaults(o.scenario);
  c.seed = o.seed;
  if (o.error_free) nav::make_error_free(c);
  if (o.lat_deg) c.start.lat = *o.lat_deg * kDeg;
  if (o.lon_deg) c.start.lon = *o.lon_deg * kDeg;
  set_if(o.height_m, c.start.h);
  set_if(o.yaw_deg, c.initial_yaw_deg);
  set_if(o.static_s, c.static_s);
  set_if(o.speed_scale, c.speed_scale);
  set_if(o.imu_hz, c.imu_hz);
  set_if(o.imu_substep_hz, c.substep_hz);
  set_if(o.truth_hz, c.truth_hz);
  if (o.phi_mz_deg) c.ldv.truth.phi_mz = *o.phi_mz_deg * kDeg;
  if (o.dtheta1_deg) c.ldv.truth.dtheta1 = *o.dtheta1_deg * kDeg;
  if (o.dtheta2_deg) c.ldv.truth.dtheta2 = *o.dtheta2_deg * kDeg;
  set_if(o.ldv_scale, c.ldv.truth.scale);
  set_if(o.ldv_noise, c.ldv.noise_mps);
  set_if(o.ldv_dropout, c.ldv.dropout_fraction);
  set_if(o.ldv_rate, c.ldv.rate_hz);
  set_if(o.ldv_delay, c.ldv.delay_s);
  set_if(o.odometer_scale, c.odometer.scale);
  set_if(o.odometer_slip, c.odometer.slip_per_mps2);
  set_if(o.odometer_noise, c.odometer.noise_mps);
  set_if(o.odometer_quantum, c.odometer.quantum_mps);
  set_if(o.odometer_rate, c.odometer.rate_hz);
  const auto vec = [](const std::vector<double>& v) { return nav::Vec3(v[0], v[1], v[2]); };
  if (o.lever_arm) c.ldv.lever_arm_b = vec(*o.lever_arm);
  if (o.gnss_antenna) c.gnss.antenna_b = vec(*o.gnss_antenna);
  if (o.no_slip_point) c.no_slip_point_b = vec(*o.no_slip_point);
  set_if(o.gyro_bias, c.imu.gyro_bias_deg_h);
  set_if(o.accel_bias, c.imu.accel_bias_ug);
  set_if(o.arw, c.imu.arw_deg_rth);
  set_if(o.vrw, c.imu.vrw_ug_rthz);
  set_if(o.gnss_sigma_h, c.gnss.sigma_horizontal_m);
  set_if(o.gnss_sigma_u, c.gnss.sigma_up_m);
  set_if(o.gnss_rate, c.gnss.rate_hz);
  set_if(o.outlier_fraction, c.gnss.outlier_fraction);
  set_if(o.outlier_m, c.gnss.outlier_m);
  set_if(o.gnss_time_offset, c.gnss.time_offset_s);
  set_if(o.gnss_latency, c.gnss.latency_s);
  set_if(o.gnss_correlation, c.gnss.correlation_s);
  for (const std::string& s : o.outages) c.gnss.outages.push_back(parse_outage(s, "--gnss-outage"));
  set_if(o.bounce_m, c.roughness.bounce_amplitude_m);
  if (o.pitch_osc_deg) c.roughness.pitch_amplitude_rad = *o.pitch_osc_deg * kDeg;
  set_if(o.load_change_deg, c.load_change_deg);
  // Checks of one option against another, named as the user wrote them.
  if (!(c.substep_hz >= c.imu_hz))
    throw std::invalid_argument(fmt::format("--imu-substep-hz {} is below the IMU's rate of {} Hz", c.substep_hz, c.imu_hz));
  if (c.gnss.time_offset_s * c.imu_hz >= 1.0)
    throw std::invalid_argument(fmt::format("--gnss-time-offset-s {} is not within one IMU interval ({} s at {} Hz)", c.gnss.time_offset_s,
                                            1.0 / c.imu_hz, c.imu_hz));
  return c;
}

}  // namespace

// The drive is written under a temporary name beside OUT and takes OUT's place only when whole: an
// interrupted or failed simulation leaves no folder that a reader could take for a drive.
nlohmann::json run_sim_drive(const nav::ScenarioConfig& config, const std::filesystem::path& out,
                             const GlobalOptions& global) {
  const std::string suffix = "-" + std::to_string(getpid());
  const std::filesystem::path partial = out.string() + ".partial" + suffix, old = out.string() + ".old" + suffix;
  std::filesystem::remove_all(partial);
  nlohmann::json j;
  try {
    nav::DriveWriter writer(partial);
    rig::ProgressBar bar("sim-drive " + config.name, !global.quiet);
    const nav::SimulationSummary summary = nav::simulate_drive(config, writer, bar.reporter());
    writer.close();
    bar.finish();
    j = rig::simulated_drive_json(config, summary, global.command_line);
    rig::write_json_file(partial / "drive.json", j);
  } catch (...) {
    std::filesystem::remove_all(partial);
    throw;
  }
  if (std::filesystem::exists(out)) std::filesystem::rename(out, old);
  std::filesystem::rename(partial, out);
  std::filesystem::remove_all(old);
  return j;
}

void add_sim_drive_command(CLI::App& app, const GlobalOptions& global) {
  auto o = std::make_shared<Overrides>();
  CLI::App* cmd = app.add_subcommand(
      "sim-drive",
      "Simulate a drive: true trajectory, IMU (integrated from the continuous motion, plus sensor errors), 2D LDV, DGPS.\n"
      "Writes DIR/imu.csv, ldv.csv, gnss.csv, truth.csv and drive.json (docs/drive-format.md).");
  cmd->add_option("--scenario", o->scenario, "Scenario")->check(CLI::IsMember(nav::scenario_names()))->capture_default_str();
  cmd->add_option("--seed", o->seed, "Random seed: the same seed gives the same drive")->capture_default_str();
  cmd->add_option("--out", o->out, "Drive folder to write")->required();
  cmd->add_flag("--error-free", o->error_free, "Zero every sensor error (the simulator's floor), before the overrides below");
  auto* g = "Route";
  cmd->add_option("--lat-deg", o->lat_deg, "Start latitude")->group(g)->check(finite_in(-89.0, 89.0));
  cmd->add_option("--lon-deg", o->lon_deg, "Start longitude")->group(g)->check(finite_in(-180.0, 180.0));
  cmd->add_option("--height-m", o->height_m, "Start height above the ellipsoid")->group(g)->check(finite_in(-500.0, 9000.0));
  cmd->add_option("--yaw-deg", o->yaw_deg, "Initial heading, counter-clockwise from North")->group(g)->check(finite_in(-360.0, 360.0));
  cmd->add_option("--static-s", o->static_s, "Standing time at the start (alignment)")->group(g)->check(kFinitePositive);
  cmd->add_option("--speed-scale", o->speed_scale, "Multiplies every driving speed")->group(g)->check(kFinitePositive);
  cmd->add_option("--bounce-m", o->bounce_m, "Body bounce amplitude (road roughness)")->group(g)->check(finite_in(0.0, 0.2));
  cmd->add_option("--pitch-osc-deg", o->pitch_osc_deg, "Body pitch oscillation amplitude")->group(g)->check(finite_in(0.0, 5.0));
  cmd->add_option("--load-change-deg", o->load_change_deg, "Body pitch step when the load changes at the far end")->group(g)->check(finite_in(-5.0, 5.0));
  cmd->add_option("--no-slip-point-m", o->no_slip_point, "The rear axle's middle from the IMU in b: X,Y,Z (an IMU ahead of it slips in turns)")
      ->group(g)->expected(3)->delimiter(',')->check(kLeverArmComponent);
  g = "2D LDV truth (dtheta_i = theta_i - theta_d)";
  cmd->add_option("--ldv-phi-mz-deg", o->phi_mz_deg, "Heading misalignment (default -0.28691)")->group(g)->check(finite_in(-10.0, 10.0));
  cmd->add_option("--ldv-dtheta1-deg", o->dtheta1_deg, "Probe 1 inclination error (default -1.21587)")->group(g)->check(finite_in(-10.0, 10.0));
  cmd->add_option("--ldv-dtheta2-deg", o->dtheta2_deg, "Probe 2 inclination error (default 0.01007)")->group(g)->check(finite_in(-10.0, 10.0));
  cmd->add_option("--ldv-scale", o->ldv_scale, "Common scale error (0.001 = +0.1 %)")->group(g)->check(finite_in(-0.5, 0.5));
  cmd->add_option("--ldv-noise-mps", o->ldv_noise, "White noise per probe and sample (default 0.003)")->group(g)->check(kFiniteNonNegative);
  cmd->add_option("--ldv-dropout-fraction", o->ldv_dropout, "Share of invalid samples, in bursts")->group(g)->check(finite_in(0.0, 0.99));
  cmd->add_option("--ldv-lever-arm-m", o->lever_arm, "LDV position relative to the IMU in b: X,Y,Z")->group(g)->expected(3)->delimiter(',')->check(kLeverArmComponent);
  cmd->add_option("--ldv-delay-s", o->ldv_delay, "Output delay: each sample reports the velocity of this long ago")->group(g)->check(kFiniteNonNegative);
  cmd->add_option("--ldv-rate-hz", o->ldv_rate, "LDV output rate (divides the IMU rate, or is a multiple of it)")->group(g)->check(kFinitePositive);
  g = "Odometer truth (its misalignments are the IMU's on the body: phi_mz and the body's pitch over the road)";
  cmd->add_option("--odometer-scale", o->odometer_scale, "Scale error (default 0.02 = +2 %)")->group(g)->check(finite_in(-0.09, 0.09));
  cmd->add_option("--odometer-slip-per-mps2", o->odometer_slip, "Wheel slip: share of the speed per m/s^2 of acceleration (default 0.002)")
      ->group(g)->check(finite_in(0.0, 0.05));
  cmd->add_option("--odometer-noise-mps", o->odometer_noise, "White noise per sample (default 0.02)")->group(g)->check(kFiniteNonNegative);
  cmd->add_option("--odometer-quantum-mps", o->odometer_quantum, "Resolution of the speed (default 0.01; 0: none)")->group(g)->check(kFiniteNonNegative);
  cmd->add_option("--odometer-rate-hz", o->odometer_rate, "Odometer output rate (divides the IMU rate; default 10)")->group(g)->check(kFinitePositive);
  g = "IMU";
  cmd->add_option("--imu-hz", o->imu_hz, "IMU rate (default 100)")->group(g)->check(kFinitePositive);
  cmd->add_option("--imu-substep-hz", o->imu_substep_hz, "The rate of the sub-steps that integrate the IMU's increments from the continuous motion (default 1000)")
      ->group(g)->check(kFinitePositive);
  cmd->add_option("--gyro-bias-deg-h", o->gyro_bias, "Gyro bias per axis, sign drawn per axis (default 0.003)")->group(g)->check(kFiniteNonNegative);
  cmd->add_option("--accel-bias-ug", o->accel_bias, "Accelerometer bias per axis (default 50)")->group(g)->check(kFiniteNonNegative);
  cmd->add_option("--arw-deg-rth", o->arw, "Angle random walk (default 0.0005)")->group(g)->check(kFiniteNonNegative);
  cmd->add_option("--vrw-ug-rthz", o->vrw, "Velocity random walk (default 10)")->group(g)->check(kFiniteNonNegative);
  g = "DGPS";
  cmd->add_option("--gnss-rate-hz", o->gnss_rate, "Fix rate (default 10)")->group(g)->check(kFinitePositive);
  cmd->add_option("--gnss-sigma-h-m", o->gnss_sigma_h, "Horizontal noise per axis (default 0.1)")->group(g)->check(kFiniteNonNegative);
  cmd->add_option("--gnss-sigma-u-m", o->gnss_sigma_u, "Height noise (default 0.02)")->group(g)->check(kFiniteNonNegative);
  cmd->add_option("--gnss-antenna-m", o->gnss_antenna, "The antenna from the IMU in b: X,Y,Z (the fixes are of it)")
      ->group(g)->expected(3)->delimiter(',')->check(kLeverArmComponent);
  cmd->add_option("--gnss-correlation-s", o->gnss_correlation, "Time constant of Gauss-Markov DGPS noise, same sigma (default 0: white)")
      ->group(g)->check(kFiniteNonNegative);
  cmd->add_option("--gnss-outage", o->outages, "An outage START_S:DURATION_S; repeatable")->group(g);
  cmd->add_option("--gnss-outlier-fraction", o->outlier_fraction, "Share of fixes thrown off")->group(g)->check(finite_in(0.0, 1.0));
  cmd->add_option("--gnss-outlier-m", o->outlier_m, "How far an outlier is thrown (default 20)")->group(g)->check(finite_in(0.0, 10000.0));
  cmd->add_option("--gnss-time-offset-s", o->gnss_time_offset, "The fixes' epochs after the IMU's, within one IMU interval (default 0)")
      ->group(g)->check(kFiniteNonNegative);
  cmd->add_option("--gnss-latency-s", o->gnss_latency, "Each fix is tagged this late: it holds the position of its tag minus this (default 0)")
      ->group(g)->check(kFiniteNonNegative);
  cmd->add_option("--truth-hz", o->truth_hz, "truth.csv rate (default 10)")->group(g)->check(kFinitePositive);
  cmd->callback([o, &global] {
    const nav::ScenarioConfig c = config_from(*o);
    const nlohmann::json j = run_sim_drive(c, o->out, global);
    fmt::print("wrote {}: {} scenario, seed {}, {:.0f} s, {:.1f} km\n", o->out.string(), c.name, c.seed,
               j["truth"]["route"]["duration_s"].get<double>(), j["truth"]["route"]["distance_m"].get<double>() / 1000.0);
  });
}

}  // namespace ldvrig::app
