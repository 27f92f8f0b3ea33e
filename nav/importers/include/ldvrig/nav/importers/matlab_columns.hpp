#pragma once
// MATLAB v5 (and v7.3, where libmatio reads HDF5) files through libmatio: which variables of
// which files are a drive's records, as a mapping file names them (docs/drive-format.md,
// "ldvrig import matlab"). A variable is a numeric vector, a struct's field named with dots
// ("f.x"), a leading '-' negating it; every column of a record has the same length. A MAT file's
// variables are read whole (a v5 file compresses each whole); the rows are written one by one.
#include <filesystem>
#include <optional>
#include <string>

#include "ldvrig/nav/drive_files/drive_io.hpp"
#include "ldvrig/nav/importers/gps_time_line.hpp"

namespace ldvrig::nav {

struct MatlabImu {
  std::filesystem::path file;
  std::string t;
  std::string gyro[3], accel[3];  // b's x (right), y (forward), z (up)
  // Rates (rad/s; m/s^2) sampled at t, integrated over each interval by the trapezoid rule, or
  // increments over the interval that ends at t (rad; m/s): the units' factors to SI.
  bool rates = true;
  double gyro_to_si = 1.0, accel_to_si = 1.0;
};

struct MatlabPositions {
  std::filesystem::path file;
  std::string t, lat, lon, h;
  double angle_to_rad = 1.0, h_offset_m = 0.0;  // the offset: the geoid's undulation, for heights above sea level
};

struct MatlabGnss : MatlabPositions {
  std::optional<std::string> sigma[3];  // east, north, up variables, else the constants
  double sigma_horizontal_m = 0.0, sigma_up_m = 0.0;
};

struct MatlabReference : MatlabPositions {
  std::string v[3];  // east, north, up, m/s
  std::string roll, pitch, heading;
  bool heading_is_azimuth = true;  // clockwise from North (SPAN's), else ldvrig's yaw
};

// A wheel-speed sensor's speed (odo.csv); every sample valid unless a variable says which are
// (non-zero: valid).
struct MatlabOdometer {
  std::filesystem::path file;
  std::string t, speed;
  std::optional<std::string> valid;
  double speed_to_si = 1.0;
};

struct MatlabMapping {
  MatlabImu imu;
  MatlabGnss gnss;
  std::optional<MatlabReference> reference;
  std::optional<MatlabOdometer> odometer;
};

void import_matlab(const MatlabMapping& mapping, GpsTimeLine& time_line, DriveSink& out);

}  // namespace ldvrig::nav
