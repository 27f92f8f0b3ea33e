#pragma once
// drive.json: what a drive folder is (rates, LDV design) and, for simulated drives, the truth
// that the simulator injected (docs/drive-format.md).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ldvrig/nav/inertial/navigation_run.hpp"
#include "ldvrig/nav/simulator/drive_simulator.hpp"
#include "ldvrig/nav/velocity_sensors/ldv_installation.hpp"
#include "ldvrig/nav/velocity_sensors/odometer_model.hpp"
#include "ldvrig/nav/velocity_sensors/velocity_sensor.hpp"

namespace ldvrig::rig {

nlohmann::json simulated_drive_json(const nav::ScenarioConfig& config, const nav::SimulationSummary& summary,
                                    const std::string& command_line);

// What an import (ldvrig import) knows of the drive it wrote: drive.json is made of it.
struct ImportedDrive {
  double static_s = 0.0;
  std::optional<double> imu_rate_hz;
  std::optional<double> odometer_rate_hz;  // where the sources hold a wheel speed: its mean rate
  std::optional<nav::ImuSpec> imu;
  std::optional<nav::Vec3> gnss_antenna_b;
  nlohmann::json import_report;  // generator.import: the format, the sources, what was read and skipped
};
nlohmann::json imported_drive_json(const ImportedDrive& drive, const std::string& command_line);
nlohmann::json imu_spec_json(const nav::ImuSpec& imu);  // drive.json's imu section
// A file holding drive.json's imu section, {"imu": {...}}, read and checked as drive.json's is.
nav::ImuSpec read_imu_spec_file(const std::filesystem::path& file);

struct DriveInfo {
  std::optional<std::string> ldv_serial;  // ldv.serial: the LDV that recorded the drive
  double static_s = 780.0;
  double theta_d = nav::kDesignInclinationRad;
  std::optional<double> imu_rate_hz;  // rates_hz.imu: an interval beyond 1.5 nominal ones is a gap
  nav::Vec3 gnss_antenna_b = nav::Vec3::Zero();   // gnss.antenna_m: the antenna from the IMU, in b
  nav::Vec3 no_slip_point_b = nav::Vec3::Zero();  // vehicle.no_slip_point_m: the rear axle's middle from the IMU, in b
  double ldv_rate_hz = 100.0;  // rates_hz.ldv: the calibration's track integrates the probes' noise at it
  double odometer_rate_hz = 10.0;  // rates_hz.odometer: the same for the odometer's speed noise
  std::optional<nav::LdvErrors> truth_ldv;  // simulated drives only
  std::optional<nav::OdometerErrors> truth_odometer;  // simulated drives only
  // imu: the IMU's data sheet, for the alignment's and the filters' noise and bias priors; none:
  // the paper's navigation-grade unit (imu_spec.hpp), which a command says it assumes.
  std::optional<nav::ImuSpec> imu;
};

// Reads the folder's drive.json (required); keys it does not give take the defaults above.
DriveInfo read_drive_info(const std::filesystem::path& drive_dir);

// calib.json, read and its keys checked once; each part is parsed and checked when asked for. Of
// format version 2, or of the layout before it (no format keys, the FAT's sigmas under their
// measurements' names).
class CalibrationFile {
 public:
  explicit CalibrationFile(std::filesystem::path path);
  // phi_mz_deg, dtheta1_deg, dtheta2_deg; optionally scale, lever_arm_m, delay_s.
  nav::LdvInstallation ldv(double theta_d) const;  // refused for an odometer's calibration
  // Whose calibration it is: `sensor` ("ldv" where it names none, as every LDV calibration did).
  nav::VelocitySensor sensor() const;
  // odometer.scale, odometer.pitch_misalignment_deg, odometer.heading_misalignment_deg; refused
  // for an LDV's calibration.
  nav::OdometerInstallation odometer(const nav::Vec3& no_slip_point_b) const;
  // The IMU biases as the calibration estimated them: gyro_bias_deg_h, accel_bias_ug.
  nav::ImuBiases imu_biases() const;
  // The LDV it is of (provenance.dut_serial, which the FAT and `calibrate --serial` write); none
  // where it names none.
  std::optional<std::string> dut_serial() const;

  const std::filesystem::path& path() const { return path_; }
  const nlohmann::json& content() const { return json_; }
  const std::string& sha256() const { return sha256_; }  // of the file's bytes as read

 private:
  std::filesystem::path path_;
  nlohmann::json json_;
  std::string sha256_;
  void require_sensor(nav::VelocitySensor wanted) const;
};
nlohmann::json calibration_json(const nav::LdvErrors& e);
// calib.json's odometer section: scale, pitch_misalignment_deg, heading_misalignment_deg.
nlohmann::json odometer_calibration_json(const nav::OdometerErrors& e);
// What a calib.json says of itself at its top: {"format": "ldvrig-calibration", "format_version": 2}.
nlohmann::json calibration_format_json();
nlohmann::json imu_biases_json(const nav::ImuBiases& biases);  // the keys of CalibrationFile::imu_biases
// A vector as a JSON array of three numbers, each times scale.
nlohmann::json vec3_json(const nav::Vec3& v, double scale = 1.0);

// The keys each file may hold, as paths ("truth.ldv.scale"; "generator.*" is open below it); any
// other is refused naming it. docs/drive-format.md lists the same, and a test holds the two together.
const std::vector<std::string>& drive_json_keys();
const std::vector<std::string>& calib_json_keys();

}  // namespace ldvrig::rig
