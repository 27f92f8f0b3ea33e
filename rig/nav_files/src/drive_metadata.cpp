#include "ldvrig/rig/nav_files/drive_metadata.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "ldvrig/rig/files/json_file.hpp"

namespace ldvrig::rig {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// What a mounted LDV can be off by, and beyond which a file is wrong rather than the LDV.
constexpr double kMaxAngleErrorDeg = 10.0, kMaxScaleError = 0.1, kMaxLeverArmM = 10.0, kMaxDelayS = 1.0;
constexpr int kDriveFormatVersion = 1;
// An IMU whose biases are beyond these is broken, not biased.
constexpr double kMaxGyroBiasDegH = 100.0, kMaxAccelBiasUg = 10000.0;
constexpr double kUg = 9.80665e-6;

// A key that holds three numbers, each within +-max (in unit).
nav::Vec3 vector3_in(const nlohmann::json& j, const char* key, double max, const std::filesystem::path& path, const char* unit,
                     const char* meaning) {
  if (!j.contains(key)) throw InputError(fmt::format("{}: key '{}' is missing ({})", path.string(), key, meaning));
  const nlohmann::json& l = j[key];
  if (!l.is_array() || l.size() != 3 || !l[0].is_number() || !l[1].is_number() || !l[2].is_number())
    throw InputError(fmt::format("{}: key '{}' must be an array of 3 numbers ({})", path.string(), key, meaning));
  for (const auto& x : l)
    if (!(std::abs(x.get<double>()) <= max))
      throw InputError(fmt::format("{}: key '{}' has {}: each must be -{:g} .. {:g} {}", path.string(), key, x.dump(), max, max, unit));
  return {l[0].get<double>(), l[1].get<double>(), l[2].get<double>()};
}

nlohmann::json vec_json(const nav::Vec3& v, double scale) { return {v.x() * scale, v.y() * scale, v.z() * scale}; }
}  // namespace

nlohmann::json calibration_json(const nav::LdvErrors& e) {
  return {{"phi_mz_deg", e.phi_mz / kDeg}, {"dtheta1_deg", e.dtheta1 / kDeg}, {"dtheta2_deg", e.dtheta2 / kDeg},
          {"scale", e.scale}};
}

nlohmann::json simulated_drive_json(const nav::ScenarioConfig& c, const nav::SimulationSummary& s,
                                    const std::string& command_line) {
  nlohmann::json outages = nlohmann::json::array();
  for (const nav::GnssOutage& o : c.gnss.outages) outages.push_back({{"start_s", o.start_s}, {"duration_s", o.duration_s}});
  nlohmann::json truth_ldv = calibration_json(c.ldv.truth);
  truth_ldv["lever_arm_m"] = vec_json(c.ldv.lever_arm_b, 1.0);
  truth_ldv["delay_s"] = c.ldv.delay_s;
  truth_ldv["noise_mps"] = c.ldv.noise_mps;
  truth_ldv["dropout_fraction"] = c.ldv.dropout_fraction;
  return {
      {"format", "ldvrig-drive"},
      {"format_version", kDriveFormatVersion},
      {"generator", {{"software", software_json()}, {"command_line", command_line}, {"scenario", c.name}, {"seed", c.seed}}},
      {"static_s", c.static_s},
      {"rates_hz", {{"imu", c.imu_hz}, {"ldv", c.ldv.rate_hz}, {"gnss", c.gnss.rate_hz}, {"truth", c.truth_hz}}},
      {"ldv", {{"theta_d_deg", c.ldv.theta_d / kDeg}, {"wavelength_m", nav::kWavelengthM},
               {"convention", "dtheta_i = theta_i - theta_d; C_m_b = Rz(phi_mz) (see nav/include/ldvrig/nav/ldv_model.hpp)"}}},
      {"truth",
       {{"ldv", truth_ldv},
        {"imu", {{"gyro_bias_deg_h", vec_json(s.imu_errors.gyro_bias, 3600.0 / kDeg)},
                 {"accel_bias_ug", vec_json(s.imu_errors.accel_bias, 1.0 / kUg)},
                 {"arw_deg_rth", c.imu.arw_deg_rth},
                 {"vrw_ug_rthz", c.imu.vrw_ug_rthz}}},
        {"gnss", {{"sigma_horizontal_m", c.gnss.sigma_horizontal_m}, {"sigma_up_m", c.gnss.sigma_up_m},
                  {"outages", outages}, {"outlier_fraction", c.gnss.outlier_fraction}, {"outlier_m", c.gnss.outlier_m}}},
        {"route", {{"duration_s", s.duration_s}, {"distance_m", s.distance_m},
                   {"max_displacement_m", s.max_displacement_m}, {"speed_scale", c.speed_scale},
                   {"initial_yaw_deg", c.initial_yaw_deg},
                   {"start", {{"lat_deg", c.start.lat / kDeg}, {"lon_deg", c.start.lon / kDeg}, {"h_m", c.start.h}}}}}}},
  };
}

DriveInfo read_drive_info(const std::filesystem::path& dir) {
  DriveInfo info;
  const std::filesystem::path file = dir / "drive.json";
  if (std::error_code ec; !std::filesystem::exists(file, ec))
    throw InputError(file.string() + ": no such file: a drive folder holds drive.json beside its CSV files (docs/drive-format.md)");
  const nlohmann::json j = read_json_object(file);
  if (const std::string format = require_text(j, "format", file); format != "ldvrig-drive")
    throw InputError(file.string() + ": key 'format' is \"" + format + "\", not \"ldvrig-drive\": not a drive of ldvrig");
  const double version = require_number(j, "format_version", file);
  if (version != kDriveFormatVersion)
    throw InputError(fmt::format("{}: format_version {:g}, and this ldvrig reads version {}: convert the drive or use the ldvrig that "
                                 "wrote it",
                                 file.string(), version, kDriveFormatVersion));
  info.static_s = number_in(j, "static_s", info.static_s, 1.0, 86400.0, file, " s");
  // Open at both ends: at 0 or 90 deg the probes see no forward speed, and the model divides by it.
  info.theta_d = number_in(j, "ldv.theta_d_deg", info.theta_d / kDeg, 1.0, 89.0, file, " deg") * kDeg;
  number_in(j, "ldv.wavelength_m", nav::kWavelengthM, 1e-7, 1e-5, file, " m");
  info.ldv_rate_hz = number_in(j, "rates_hz.ldv", info.ldv_rate_hz, 1.0, 100000.0, file, " Hz");
  if (has_key(j, "truth.ldv", file)) {
    nav::LdvErrors e;
    e.phi_mz = number_in(j, "truth.ldv.phi_mz_deg", std::nullopt, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, file, " deg") * kDeg;
    e.dtheta1 = number_in(j, "truth.ldv.dtheta1_deg", std::nullopt, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, file, " deg") * kDeg;
    e.dtheta2 = number_in(j, "truth.ldv.dtheta2_deg", std::nullopt, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, file, " deg") * kDeg;
    e.scale = number_in(j, "truth.ldv.scale", 0.0, -kMaxScaleError, kMaxScaleError, file);
    info.truth_ldv = e;
  }
  return info;
}

nav::LdvInstallation read_calibration(const std::filesystem::path& path, double theta_d) {
  const nlohmann::json j = read_json_object(path);
  nav::LdvInstallation ldv;
  ldv.theta_d = theta_d;
  nav::LdvErrors& e = ldv.errors;
  e.phi_mz = number_in(j, "phi_mz_deg", std::nullopt, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, path, " deg") * kDeg;
  e.dtheta1 = number_in(j, "dtheta1_deg", std::nullopt, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, path, " deg") * kDeg;
  e.dtheta2 = number_in(j, "dtheta2_deg", std::nullopt, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, path, " deg") * kDeg;
  e.scale = number_in(j, "scale", 0.0, -kMaxScaleError, kMaxScaleError, path);
  if (j.contains("lever_arm_m")) ldv.lever_arm_b = vector3_in(j, "lever_arm_m", kMaxLeverArmM, path, "m", "x, y, z in m");
  ldv.delay_s = number_in(j, "delay_s", 0.0, -kMaxDelayS, kMaxDelayS, path, " s");
  return ldv;
}

nlohmann::json imu_biases_json(const nav::ImuBiases& b) {
  return {{"gyro_bias_deg_h", vec_json(b.gyro, 3600.0 / kDeg)}, {"accel_bias_ug", vec_json(b.accel, 1.0 / kUg)}};
}

nav::ImuBiases read_imu_biases(const std::filesystem::path& path) {
  const nlohmann::json j = read_json_object(path);
  const char* why = "x, y, z in b; `ldvrig calibrate` writes it";
  nav::ImuBiases b;
  b.gyro = vector3_in(j, "gyro_bias_deg_h", kMaxGyroBiasDegH, path, "deg/h", why) * (kDeg / 3600.0);
  b.accel = vector3_in(j, "accel_bias_ug", kMaxAccelBiasUg, path, "ug", why) * kUg;
  return b;
}

}  // namespace ldvrig::rig
