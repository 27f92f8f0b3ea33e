#include "ldvrig/rig/nav_files/drive_metadata.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "ldvrig/rig/files/json_file.hpp"
#include "ldvrig/rig/files/json_known_keys.hpp"
#include "ldvrig/rig/files/sha256_file.hpp"

namespace ldvrig::rig {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// What a mounted LDV can be off by, and beyond which a file is wrong rather than the LDV.
constexpr double kMaxAngleErrorDeg = 10.0, kMaxScaleError = 0.1, kMaxLeverArmM = 10.0, kMaxDelayS = 1.0;
constexpr int kDriveFormatVersion = 1;
// An IMU whose biases are beyond these is broken, not biased.
constexpr double kMaxGyroBiasDegH = 100.0, kMaxAccelBiasUg = 10000.0;
constexpr double kUg = 9.80665e-6;

// A key (a path: "gnss.antenna_m") that holds three numbers, each within +-max (in unit).
nav::Vec3 vector3_in(const nlohmann::json& j, const std::string& key, double max, const std::filesystem::path& path, const char* unit,
                     const char* meaning) {
  const nlohmann::json* at = &j;
  for (std::size_t from = 0; at != nullptr;) {
    const std::size_t dot = key.find('.', from);
    const std::string part = key.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    at = at->is_object() && at->contains(part) ? &(*at)[part] : nullptr;
    if (dot == std::string::npos) break;
    from = dot + 1;
  }
  if (at == nullptr) throw InputError(fmt::format("{}: key '{}' is missing ({})", path.string(), key, meaning));
  const nlohmann::json& l = *at;
  if (!l.is_array() || l.size() != 3 || !l[0].is_number() || !l[1].is_number() || !l[2].is_number())
    throw InputError(fmt::format("{}: key '{}' must be an array of 3 numbers ({})", path.string(), key, meaning));
  for (const auto& x : l)
    if (!(std::abs(x.get<double>()) <= max))
      throw InputError(fmt::format("{}: key '{}' has {}: each must be -{:g} .. {:g} {}", path.string(), key, x.dump(), max, max, unit));
  return {l[0].get<double>(), l[1].get<double>(), l[2].get<double>()};
}

std::string nonempty_text(const nlohmann::json& j, const char* key, const std::filesystem::path& path) {
  std::string text = require_text(j, key, path);
  if (text.empty()) throw InputError(fmt::format("{}: key '{}' is empty: it names the LDV by its serial", path.string(), key));
  return text;
}


// The keys of drive.json (docs/drive-format.md): what simulated_drive_json writes; a real drive's
// logger writes a subset. What only people read is open below its section ("generator.*").
const std::vector<std::string> kDriveJsonKeys{
    "format", "format_version", "generator.*", "static_s",
    "imu.gyro_bias_deg_h", "imu.accel_bias_ug", "imu.arw_deg_rth", "imu.vrw_ug_rthz", "imu.gyro_bias_instability_deg_h",
    "imu.accel_bias_instability_ug", "imu.bias_correlation_s",
    "rates_hz.imu", "rates_hz.ldv", "rates_hz.gnss", "rates_hz.truth", "rates_hz.odometer",
    "ldv.serial", "ldv.theta_d_deg", "ldv.wavelength_m", "ldv.convention",
    "truth.ldv.phi_mz_deg", "truth.ldv.dtheta1_deg", "truth.ldv.dtheta2_deg", "truth.ldv.scale", "truth.ldv.lever_arm_m",
    "truth.ldv.delay_s", "truth.ldv.noise_mps", "truth.ldv.dropout_fraction",
    "truth.odometer.scale", "truth.odometer.pitch_misalignment_deg", "truth.odometer.pitch_misalignment_start_deg",
    "truth.odometer.heading_misalignment_deg",
    "truth.odometer.slip_per_mps2", "truth.odometer.noise_mps", "truth.odometer.quantum_mps",
    "truth.imu.gyro_bias_deg_h", "truth.imu.accel_bias_ug", "truth.imu.arw_deg_rth", "truth.imu.vrw_ug_rthz",
    "truth.gnss.sigma_horizontal_m", "truth.gnss.sigma_up_m", "truth.gnss.outages", "truth.gnss.outlier_fraction",
    "truth.gnss.outlier_m", "truth.gnss.time_offset_s", "truth.gnss.latency_s",
    "truth.gnss.correlation_s",
    "gnss.antenna_m", "vehicle.no_slip_point_m",
    "truth.route.duration_s", "truth.route.distance_m", "truth.route.max_displacement_m", "truth.route.speed_scale",
    "truth.route.initial_yaw_deg", "truth.route.start.lat_deg", "truth.route.start.lon_deg", "truth.route.start.h_m"};

constexpr const char* kCalibFormat = "ldvrig-calibration";
constexpr int kCalibFormatVersion = 2;

// The keys of calib.json (version 2): what `ldvrig calibrate` and the FAT's calibration_file phase
// write, one name per quantity.
const std::vector<std::string> kCalibJsonKeys{
    "format", "format_version", "phi_mz_deg", "dtheta1_deg", "dtheta2_deg", "scale", "lever_arm_m", "delay_s",
    "sigma_phi_mz_deg", "sigma_dtheta1_deg", "sigma_dtheta2_deg", "sigma_scale", "sigma_lever_arm_m", "sigma_delay_s",
    "gnss_antenna_m", "sigma_gnss_antenna_m",
    // an odometer's calibration (sensor: odometer) in place of the LDV's angles
    "sensor", "odometer.scale", "odometer.pitch_misalignment_deg", "odometer.heading_misalignment_deg",
    "odometer.sigma_scale", "odometer.sigma_pitch_misalignment_deg", "odometer.sigma_heading_misalignment_deg",
    // calibrate
    "estimator", "forward_filter.*", "gyro_bias_deg_h", "sigma_gyro_bias_deg_h", "accel_bias_ug", "sigma_accel_bias_ug",
    "updates", "rejected_fixes", "ldv_rows_skipped", "ldv_rows_rejected", "restarts", "outage_restarts", "maneuvers.*",
    "innovation_autocorrelation",
    "options.*", "warnings", "calibrated", "software.*", "drive", "navigation.*", "convergence_csv",
    // the FAT
    "phi_mz_note", "provenance.*"};

// Layout 1, before calib.json said its format: no format keys, and the FAT's sigmas named after
// the FAT's measurements. Read as it is; only people read the sigmas.
const std::vector<std::pair<std::string, std::string>> kRenamedInVersion2{
    {"dtheta1_sigma_deg", "sigma_dtheta1_deg"}, {"dtheta2_sigma_deg", "sigma_dtheta2_deg"}, {"scale_sigma", "sigma_scale"}};

std::vector<std::string> layout_1_keys() {
  std::vector<std::string> keys(kCalibJsonKeys.begin() + 2, kCalibJsonKeys.end());
  for (const auto& [old_name, name] : kRenamedInVersion2) keys.push_back(old_name);
  return keys;
}

nlohmann::json read_calibration_json(const std::filesystem::path& path) {
  nlohmann::json j = read_json_object(path);
  if (!j.contains("format")) {
    refuse_unknown_json_keys(j, layout_1_keys(), path);
    return j;
  }
  if (const std::string format = require_text(j, "format", path); format != kCalibFormat)
    throw InputError(path.string() + ": key 'format' is \"" + format + "\", not \"" + kCalibFormat + "\": not a calibration of ldvrig");
  const double version = require_number(j, "format_version", path);
  if (version != kCalibFormatVersion)
    throw InputError(fmt::format("{}: format_version {:g}, and this ldvrig reads version {} (and the layout before it, without a "
                                 "format): use the ldvrig that wrote it",
                                 path.string(), version, kCalibFormatVersion));
  for (const auto& [old_name, name] : kRenamedInVersion2)
    if (j.contains(old_name))
      throw InputError(fmt::format("{}: key '{}' is the name of the layout before format_version 2, which calls it {}", path.string(),
                                   old_name, name));
  refuse_unknown_json_keys(j, kCalibJsonKeys, path);
  return j;
}
}  // namespace

nlohmann::json calibration_format_json() { return {{"format", kCalibFormat}, {"format_version", kCalibFormatVersion}}; }

nlohmann::json calibration_json(const nav::LdvErrors& e) {
  return {{"phi_mz_deg", e.phi_mz / kDeg}, {"dtheta1_deg", e.dtheta1 / kDeg}, {"dtheta2_deg", e.dtheta2 / kDeg},
          {"scale", e.scale}};
}

nlohmann::json odometer_calibration_json(const nav::OdometerErrors& e) {
  return {{"scale", e.scale}, {"pitch_misalignment_deg", e.pitch / kDeg}, {"heading_misalignment_deg", e.heading / kDeg}};
}

nlohmann::json imu_spec_json(const nav::ImuSpec& imu) {
  return {{"gyro_bias_deg_h", imu.gyro_bias_deg_h}, {"accel_bias_ug", imu.accel_bias_ug}, {"arw_deg_rth", imu.arw_deg_rth},
          {"vrw_ug_rthz", imu.vrw_ug_rthz}, {"gyro_bias_instability_deg_h", imu.gyro_bias_instability_deg_h},
          {"accel_bias_instability_ug", imu.accel_bias_instability_ug}, {"bias_correlation_s", imu.bias_correlation_s}};
}

nlohmann::json imported_drive_json(const ImportedDrive& d, const std::string& command_line) {
  nlohmann::json j = {
      {"format", "ldvrig-drive"},
      {"format_version", kDriveFormatVersion},
      {"generator", {{"software", software_json()}, {"command_line", command_line}, {"import", d.import_report}}},
      {"static_s", d.static_s},
  };
  if (d.imu) j["imu"] = imu_spec_json(*d.imu);
  if (d.imu_rate_hz) j["rates_hz"]["imu"] = *d.imu_rate_hz;
  if (d.odometer_rate_hz) j["rates_hz"]["odometer"] = *d.odometer_rate_hz;
  if (d.gnss_antenna_b) j["gnss"]["antenna_m"] = vec3_json(*d.gnss_antenna_b);
  return j;
}

nlohmann::json simulated_drive_json(const nav::ScenarioConfig& c, const nav::SimulationSummary& s,
                                    const std::string& command_line) {
  nlohmann::json outages = nlohmann::json::array();
  for (const nav::GnssOutage& o : c.gnss.outages) outages.push_back({{"start_s", o.start_s}, {"duration_s", o.duration_s}});
  nlohmann::json truth_ldv = calibration_json(c.ldv.truth);
  truth_ldv["lever_arm_m"] = vec3_json(c.ldv.lever_arm_b);
  truth_ldv["delay_s"] = c.ldv.delay_s;
  truth_ldv["noise_mps"] = c.ldv.noise_mps;
  truth_ldv["dropout_fraction"] = c.ldv.dropout_fraction;
  return {
      {"format", "ldvrig-drive"},
      {"format_version", kDriveFormatVersion},
      {"generator", {{"software", software_json()}, {"command_line", command_line}, {"scenario", c.name}, {"seed", c.seed}}},
      {"static_s", c.static_s},
      {"imu", imu_spec_json(c.imu)},
      {"gnss", {{"antenna_m", vec3_json(c.gnss.antenna_b)}}},
      {"vehicle", {{"no_slip_point_m", vec3_json(c.no_slip_point_b)}}},
      {"rates_hz",
       {{"imu", c.imu_hz}, {"ldv", c.ldv.rate_hz}, {"gnss", c.gnss.rate_hz}, {"truth", c.truth_hz}, {"odometer", c.odometer.rate_hz}}},
      {"ldv", {{"theta_d_deg", c.ldv.theta_d / kDeg}, {"wavelength_m", nav::kWavelengthM},
               {"convention", "dtheta_i = theta_i - theta_d; C_m_b = Rz(phi_mz) (see docs/conventions.md)"}}},
      {"truth",
       {{"ldv", truth_ldv},
        {"odometer", {{"scale", c.odometer.scale}, {"pitch_misalignment_deg", s.odometer_pitch_end_rad / kDeg},
                      {"pitch_misalignment_start_deg", s.odometer_pitch_start_rad / kDeg},
                      {"heading_misalignment_deg", c.ldv.truth.phi_mz / kDeg}, {"slip_per_mps2", c.odometer.slip_per_mps2},
                      {"noise_mps", c.odometer.noise_mps}, {"quantum_mps", c.odometer.quantum_mps}}},
        {"imu", {{"gyro_bias_deg_h", vec3_json(s.imu_errors.gyro_bias, 3600.0 / kDeg)},
                 {"accel_bias_ug", vec3_json(s.imu_errors.accel_bias, 1.0 / kUg)},
                 {"arw_deg_rth", c.imu.arw_deg_rth},
                 {"vrw_ug_rthz", c.imu.vrw_ug_rthz}}},
        {"gnss", {{"sigma_horizontal_m", c.gnss.sigma_horizontal_m}, {"sigma_up_m", c.gnss.sigma_up_m},
                  {"outages", outages}, {"outlier_fraction", c.gnss.outlier_fraction}, {"outlier_m", c.gnss.outlier_m},
                  {"time_offset_s", c.gnss.time_offset_s}, {"latency_s", c.gnss.latency_s},
                  {"correlation_s", c.gnss.correlation_s}}},
        {"route", {{"duration_s", s.duration_s}, {"distance_m", s.distance_m},
                   {"max_displacement_m", s.max_displacement_m}, {"speed_scale", c.speed_scale},
                   {"initial_yaw_deg", c.initial_yaw_deg},
                   {"start", {{"lat_deg", c.start.lat / kDeg}, {"lon_deg", c.start.lon / kDeg}, {"h_m", c.start.h}}}}}}},
  };
}

namespace {

// imu: the IMU's data sheet. The four figures every data sheet gives are required; the bias
// instability, where not given, is a thirtieth of the gyro's bias and a hundredth of the
// accelerometer's (the default unit's ratios), over an hour.
nav::ImuSpec imu_spec_in(const nlohmann::json& j, const std::filesystem::path& file) {
  nav::ImuSpec s;
  s.gyro_bias_deg_h = number_in(j, "imu.gyro_bias_deg_h", std::nullopt, 0.0, 3600.0, file, " deg/h");
  s.accel_bias_ug = number_in(j, "imu.accel_bias_ug", std::nullopt, 0.0, 100000.0, file, " ug");
  s.arw_deg_rth = number_in(j, "imu.arw_deg_rth", std::nullopt, 0.0, 10.0, file, " deg/sqrt(h)");
  s.vrw_ug_rthz = number_in(j, "imu.vrw_ug_rthz", std::nullopt, 0.0, 10000.0, file, " ug/sqrt(Hz)");
  s.gyro_bias_instability_deg_h =
      number_in(j, "imu.gyro_bias_instability_deg_h", s.gyro_bias_deg_h / 30.0, 0.0, 3600.0, file, " deg/h");
  s.accel_bias_instability_ug = number_in(j, "imu.accel_bias_instability_ug", s.accel_bias_ug / 100.0, 0.0, 100000.0, file, " ug");
  s.bias_correlation_s = number_in(j, "imu.bias_correlation_s", s.bias_correlation_s, 1.0, 1e6, file, " s");
  return s;
}

}  // namespace

nav::ImuSpec read_imu_spec_file(const std::filesystem::path& file) {
  const nlohmann::json j = read_json_object(file);
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const std::string& key : kDriveJsonKeys)
      if (key.starts_with("imu.")) k.push_back(key);
    return k;
  }();
  refuse_unknown_json_keys(j, keys, file);
  if (!has_key(j, "imu", file))
    throw InputError(file.string() + ": no key 'imu': the file holds drive.json's imu section, {\"imu\": {\"gyro_bias_deg_h\": ...}}");
  return imu_spec_in(j, file);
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
  refuse_unknown_json_keys(j, kDriveJsonKeys, file);
  if (has_key(j, "ldv.serial", file)) info.ldv_serial = nonempty_text(j, "ldv.serial", file);
  info.static_s = number_in(j, "static_s", info.static_s, 1.0, 86400.0, file, " s");
  // Open at both ends: at 0 or 90 deg the probes see no forward speed, and the model divides by it.
  info.theta_d = number_in(j, "ldv.theta_d_deg", info.theta_d / kDeg, 1.0, 89.0, file, " deg") * kDeg;
  number_in(j, "ldv.wavelength_m", nav::kWavelengthM, 1e-7, 1e-5, file, " m");
  if (has_key(j, "rates_hz.imu", file)) info.imu_rate_hz = number_in(j, "rates_hz.imu", std::nullopt, 1.0, 100000.0, file, " Hz");
  const char* in_b = "x, y, z in m from the IMU, in its frame b (x right, y forward, z up)";
  if (has_key(j, "gnss.antenna_m", file)) info.gnss_antenna_b = vector3_in(j, "gnss.antenna_m", kMaxLeverArmM, file, "m", in_b);
  if (has_key(j, "vehicle.no_slip_point_m", file))
    info.no_slip_point_b = vector3_in(j, "vehicle.no_slip_point_m", kMaxLeverArmM, file, "m", in_b);
  info.ldv_rate_hz = number_in(j, "rates_hz.ldv", info.ldv_rate_hz, 1.0, 100000.0, file, " Hz");
  info.odometer_rate_hz = number_in(j, "rates_hz.odometer", info.odometer_rate_hz, 1.0, 100000.0, file, " Hz");
  if (has_key(j, "imu", file)) info.imu = imu_spec_in(j, file);
  if (has_key(j, "truth.ldv", file)) {
    nav::LdvErrors e;
    e.phi_mz = number_in(j, "truth.ldv.phi_mz_deg", std::nullopt, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, file, " deg") * kDeg;
    e.dtheta1 = number_in(j, "truth.ldv.dtheta1_deg", std::nullopt, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, file, " deg") * kDeg;
    e.dtheta2 = number_in(j, "truth.ldv.dtheta2_deg", std::nullopt, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, file, " deg") * kDeg;
    e.scale = number_in(j, "truth.ldv.scale", 0.0, -kMaxScaleError, kMaxScaleError, file);
    info.truth_ldv = e;
  }
  if (has_key(j, "truth.odometer", file)) {
    nav::OdometerErrors e;
    e.scale = number_in(j, "truth.odometer.scale", std::nullopt, -kMaxScaleError, kMaxScaleError, file);
    e.pitch = number_in(j, "truth.odometer.pitch_misalignment_deg", std::nullopt, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, file, " deg") * kDeg;
    e.heading = number_in(j, "truth.odometer.heading_misalignment_deg", std::nullopt, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, file, " deg") * kDeg;
    number_in(j, "truth.odometer.pitch_misalignment_start_deg", 0.0, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, file, " deg");
    info.truth_odometer = e;  // at the drive's end
  }
  return info;
}

CalibrationFile::CalibrationFile(std::filesystem::path path)
    : path_(std::move(path)), json_(read_calibration_json(path_)), sha256_(sha256_of_file(path_)) {}

std::optional<std::string> CalibrationFile::dut_serial() const {
  if (!has_key(json_, "provenance.dut_serial", path_) || json_.at("provenance").at("dut_serial").is_null()) return std::nullopt;
  return nonempty_text(json_, "provenance.dut_serial", path_);
}

nav::VelocitySensor CalibrationFile::sensor() const {
  if (!has_key(json_, "sensor", path_)) return nav::VelocitySensor::ldv;
  const std::string name = require_text(json_, "sensor", path_);
  if (const auto s = nav::sensor_named(name)) return *s;
  throw InputError(fmt::format("{}: key 'sensor' is \"{}\": a calibration is of the \"ldv\" or of the \"odometer\"",
                               path_.string(), name));
}

void CalibrationFile::require_sensor(nav::VelocitySensor wanted) const {
  if (const nav::VelocitySensor s = sensor(); s != wanted)
    throw InputError(fmt::format("{}: the calibration of the {} (key 'sensor'), not of the {}: give the {}'s calib.json",
                                 path_.string(), nav::sensor_name(s), nav::sensor_name(wanted), nav::sensor_name(wanted)));
}

nav::OdometerInstallation CalibrationFile::odometer(const nav::Vec3& no_slip_point_b) const {
  require_sensor(nav::VelocitySensor::odometer);
  nav::OdometerInstallation o;
  o.no_slip_point_b = no_slip_point_b;
  o.errors.scale = number_in(json_, "odometer.scale", std::nullopt, -kMaxScaleError, kMaxScaleError, path_);
  o.errors.pitch = number_in(json_, "odometer.pitch_misalignment_deg", std::nullopt, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, path_, " deg") * kDeg;
  o.errors.heading =
      number_in(json_, "odometer.heading_misalignment_deg", std::nullopt, -kMaxAngleErrorDeg, kMaxAngleErrorDeg, path_, " deg") * kDeg;
  return o;
}

nav::LdvInstallation CalibrationFile::ldv(double theta_d) const {
  require_sensor(nav::VelocitySensor::ldv);
  const nlohmann::json& j = json_;
  const std::filesystem::path& path = path_;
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

const std::vector<std::string>& drive_json_keys() { return kDriveJsonKeys; }
const std::vector<std::string>& calib_json_keys() { return kCalibJsonKeys; }

nlohmann::json vec3_json(const nav::Vec3& v, double scale) { return {v.x() * scale, v.y() * scale, v.z() * scale}; }

nlohmann::json imu_biases_json(const nav::ImuBiases& b) {
  return {{"gyro_bias_deg_h", vec3_json(b.gyro, 3600.0 / kDeg)}, {"accel_bias_ug", vec3_json(b.accel, 1.0 / kUg)}};
}

nav::ImuBiases CalibrationFile::imu_biases() const {
  const nlohmann::json& j = json_;
  const std::filesystem::path& path = path_;
  const char* why = "x, y, z in b; `ldvrig calibrate` writes it";
  nav::ImuBiases b;
  b.gyro = vector3_in(j, "gyro_bias_deg_h", kMaxGyroBiasDegH, path, "deg/h", why) * (kDeg / 3600.0);
  b.accel = vector3_in(j, "accel_bias_ug", kMaxAccelBiasUg, path, "ug", why) * kUg;
  return b;
}

}  // namespace ldvrig::rig
