#pragma once
// NovAtel OEM ASCII logs (OEM6/OEM7 firmware reference manuals): each line "#NAME,header;body*crc"
// or, with the short header, "%NAME,week,seconds;body*crc", its CRC-32 checked. Read into a drive:
// RAWIMUSXA and RAWIMUSA (the IMU's raw increments, scaled by the IMU type's factors), BESTPOSA
// (the GNSS positions), BESTVELA (checked and counted: ldvrig's filters take positions only),
// INSPVAXA, INSPVAA and INSPVASA (SPAN's solution, as the drive's reference). Other logs are
// skipped and counted.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ldvrig/nav/drive_files/drive_io.hpp"
#include "ldvrig/nav/importers/gps_time_line.hpp"
#include "ldvrig/nav/importers/text_source.hpp"

namespace ldvrig::nav {

// The checksum of a line: NovAtel's CRC-32 (polynomial 0xEDB88320, reflected, initial value 0,
// no final inversion) of the characters between the sync character and '*'.
std::uint32_t novatel_crc32(std::string_view text);

// The raw IMU's scale factors, per count: rad for the gyros, m/s for the accelerometers (the
// RAWIMUSX page of the OEM7 reference: the increments of these IMUs are counts over one sample).
struct NovatelImuType {
  int code = 0;
  std::string name;
  double gyro_rad_per_count = 0.0, accel_mps_per_count = 0.0;
};
const std::vector<NovatelImuType>& novatel_imu_types();
// By code or name ("11", "HG1700_AG58"); an unknown one is an error listing the known.
const NovatelImuType& novatel_imu_type(std::string_view code_or_name);

struct NovatelImportOptions {
  // RAWIMUSA does not say which IMU it is; RAWIMUSXA does, and must agree.
  std::optional<std::string> imu_type;
  // A line whose checksum is wrong is an error unless skipped (then counted and named).
  bool skip_bad_lines = false;
};

struct NovatelImportReport {
  std::optional<NovatelImuType> imu_type;
  std::map<std::string, std::size_t> logs_read, logs_skipped;  // by log name
  std::size_t other_lines = 0;                                 // not a log (a command's reply, say)
  std::vector<std::string> bad_lines;                          // "file:line: why", where skipped
  std::size_t fixes_without_solution = 0, reference_without_solution = 0;
  std::size_t velocities = 0;  // BESTVELA records, checked, not written
};

NovatelImportReport import_novatel_ascii(const std::vector<std::filesystem::path>& logs, const NovatelImportOptions& options,
                                         GpsTimeLine& time_line, DriveSink& out, ImportProgress* progress = nullptr);

}  // namespace ldvrig::nav
