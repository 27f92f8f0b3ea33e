#pragma once
// The columns of each drive file and the conversion of a record to and from them: the one
// place that defines the drive format (docs/drive-format.md), shared by readers and writers.
#include <array>
#include <span>
#include <string>
#include <string_view>

#include "ldvrig/nav/drive_files/drive_records.hpp"

namespace ldvrig::nav {

template <class Record>
struct RecordFormat;

template <>
struct RecordFormat<ImuSample> {
  static constexpr std::string_view kFile = "imu.csv";
  static constexpr std::array<std::string_view, 7> kColumns{"t", "dtheta_x", "dtheta_y", "dtheta_z", "dv_x", "dv_y", "dv_z"};
  static ImuSample from(std::span<const double> v);
  static void to(const ImuSample& r, std::span<double> v);
  // What a sample cannot be, dt after the one before (the first: as if 1 s after): an interval of
  // more than 1 s, or increments beyond 2000 deg/s and 100 g, which no navigation IMU measures.
  // Empty where it is plausible.
  static std::string step_error(double dt, const ImuSample& r);
};

template <>
struct RecordFormat<LdvSample> {
  static constexpr std::string_view kFile = "ldv.csv";
  static constexpr std::array<std::string_view, 4> kColumns{"t", "v1", "v2", "valid"};
  static LdvSample from(std::span<const double> v);  // throws std::invalid_argument on valid not 0/1
  static void to(const LdvSample& r, std::span<double> v);
};

template <>
struct RecordFormat<OdometerSample> {
  static constexpr std::string_view kFile = "odo.csv";
  static constexpr std::array<std::string_view, 3> kColumns{"t", "speed_mps", "valid"};
  static OdometerSample from(std::span<const double> v);  // throws on valid not 0/1, a speed beyond 100 m/s
  static void to(const OdometerSample& r, std::span<double> v);
};

template <>
struct RecordFormat<GnssFix> {
  static constexpr std::string_view kFile = "gnss.csv";
  static constexpr std::array<std::string_view, 7> kColumns{"t", "lat_deg", "lon_deg", "h_m", "sigma_e_m", "sigma_n_m", "sigma_u_m"};
  static GnssFix from(std::span<const double> v);  // throws on latitude or sigma out of range
  static void to(const GnssFix& r, std::span<double> v);
};

template <>
struct RecordFormat<TruthSample> {
  static constexpr std::string_view kFile = "truth.csv";
  static constexpr std::array<std::string_view, 10> kColumns{"t", "lat_deg", "lon_deg", "h_m", "ve", "vn", "vu", "pitch_deg", "roll_deg", "yaw_deg"};
  static TruthSample from(std::span<const double> v);
  static void to(const TruthSample& r, std::span<double> v);
};

}  // namespace ldvrig::nav
