#pragma once
// One navigation run over a drive folder: static alignment over the first static_s seconds from
// the first IMU sample (the drive's clock may start anywhere, a GPS week's seconds),
// then a navigator (pure INS, dead reckoning, ...) over the rest of the IMU stream, with its
// position errors against DGPS and, where the drive has it, against the truth.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "ldvrig/nav/inertial/alignment.hpp"
#include "ldvrig/nav/inertial/error_tracker.hpp"
#include "ldvrig/nav/inertial/imu_gaps.hpp"

namespace ldvrig::nav {

struct DriveReferences {
  std::vector<GnssFix> gnss;
  std::vector<TruthSample> truth;  // empty for a real drive
};
DriveReferences load_references(const std::filesystem::path& drive_dir);

// IMU biases known beforehand (a calibration of this drive, or of an earlier one of the same IMU):
// taken out of every sample before the alignment and the navigator see it.
struct ImuBiases {
  Vec3 gyro = Vec3::Zero();   // rad/s, b
  Vec3 accel = Vec3::Zero();  // m/s^2, b
};

struct NavRunOptions {
  double static_s = 780.0;  // s from the first IMU sample
  std::optional<ImuBiases> imu_biases;
  AlignmentOptions alignment;
  double series_interval_s = 1.0;  // spacing of the error time series
  std::optional<double> imu_rate_hz;  // nominal (rates_hz.imu); without it, the median interval of the static period
  double max_bridged_gap_s = ImuGapBridge::kDefaultMaxBridgedS;  // longer gaps end a segment (imu_gaps.hpp)
  // The GNSS antenna from the IMU in b (m): the fixes are of it. The start is the static fixes'
  // mean less C_b_n l, and a solution is compared with the fixes at its antenna.
  Vec3 gnss_antenna_b = Vec3::Zero();
};

struct ErrorSeriesRow {
  double t = 0.0;
  std::optional<PositionError> dgps;
  std::optional<PositionError> truth;
};

struct ErrorSummary {
  double max_horizontal_m = 0.0;
  double max_altitude_m = 0.0;
  std::size_t epochs = 0;
};

struct NavRunResult {
  AlignmentResult alignment;
  ErrorSummary vs_dgps;
  std::optional<ErrorSummary> vs_truth;
  double distance_m = 0.0;  // path length of the solution after alignment
  std::optional<double> truth_distance_m;  // path length of the truth over the same time
  double duration_s = 0.0;  // navigated time after alignment
  ImuGapSummary imu_gaps;   // over the whole drive, the static period's included
  std::vector<ErrorSeriesRow> series;
};

class Navigator {
 public:
  virtual ~Navigator() = default;
  virtual void update(const ImuSample& s) = 0;
  virtual const NavState& state() const = 0;
  // Before the first of a gap's bridging samples (imu_gaps.hpp): what the interpolation may miss.
  virtual void imu_gap(const ImuGap&) {}
  // After the last sample (a smoother's backward pass).
  virtual void finish() {}
};

using NavigatorFactory = std::function<std::unique_ptr<Navigator>(const AlignmentResult&, const DriveReferences&)>;

// progress(fraction) is called now and then; the drive's IMU must cover the static period.
// The drive's static period: static_s from the start of its first IMU sample's interval (s of
// the drive's own clock), as run_navigation aligns over it.
struct StaticInterval {
  double from_t = 0.0, end_t = 0.0;
};
StaticInterval static_period(const std::filesystem::path& drive_dir, const NavRunOptions& options);

NavRunResult run_navigation(const std::filesystem::path& drive_dir, const NavRunOptions& options,
                            const NavigatorFactory& make_navigator, const std::function<void(double)>& progress = {});

}  // namespace ldvrig::nav
