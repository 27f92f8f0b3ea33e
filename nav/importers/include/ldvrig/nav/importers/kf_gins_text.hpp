#pragma once
// KF-GINS's text files (github i2Nav-WHU/KF-GINS, README "Data format"; the i2Nav datasets use
// the same), columns separated by white space:
//   IMU:       GNSS seconds of week, angle increments x y z (rad), velocity increments x y z (m/s),
//              in the IMU frame forward-right-down (further columns, an odometer's, are ignored);
//   GNSS:      seconds of week, latitude, longitude (deg), ellipsoidal height (m), position sigma
//              north, east, down (m) (further columns, velocities, are ignored);
//   reference: GNSS week, seconds of week, latitude, longitude (deg), height (m), velocity north,
//              east, down (m/s), roll, pitch, yaw (deg, forward-right-down in North-East-Down).
// The seconds of week carry no week: a rollover is found where they drop by more than half a week.
#include <filesystem>
#include <optional>

#include "ldvrig/nav/drive_files/drive_io.hpp"
#include "ldvrig/nav/importers/gps_time_line.hpp"
#include "ldvrig/nav/importers/text_source.hpp"

namespace ldvrig::nav {

struct KfGinsFiles {
  std::filesystem::path imu, gnss;
  std::optional<std::filesystem::path> reference;
};

void import_kf_gins(const KfGinsFiles& files, GpsTimeLine& time_line, DriveSink& out, ImportProgress* progress = nullptr);

}  // namespace ldvrig::nav
