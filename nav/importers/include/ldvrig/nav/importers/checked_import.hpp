#pragma once
// Between an importer and the drive's writer: every record checked as the drive's readers check
// theirs (docs/drive-format.md: ranges, IMU increments, time strictly increasing in each file), and
// what the records say of the drive gathered on the way: counts, time span, the IMU's interval and
// where the first standstill ends. A record that fails throws std::invalid_argument, which the
// importer names with its source's file and line (deliver()).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "ldvrig/nav/drive_files/drive_io.hpp"
#include "ldvrig/nav/importers/static_period_finder.hpp"
#include "ldvrig/nav/importers/text_source.hpp"

namespace ldvrig::nav {

struct ImportCounts {
  std::size_t imu = 0, gnss = 0, reference = 0, odometer = 0;
  std::optional<double> first_imu_t, last_imu_t;
  std::optional<double> first_odometer_t, last_odometer_t;
};

class CheckedImport final : public DriveSink {
 public:
  explicit CheckedImport(DriveSink& out) : out_(out) {}
  void imu(const ImuSample& s) override;
  void ldv(const LdvSample& s) override;
  void gnss(const GnssFix& f) override;
  void truth(const TruthSample& s) override;  // a reference solution (INSPVAXA, KF-GINS's truth file)
  void odometer(const OdometerSample& s) override;

  const ImportCounts& counts() const { return counts_; }
  // The median of the first thousand IMU intervals, s; none before two samples.
  std::optional<double> imu_interval_s() const;
  std::optional<double> found_static_s() const { return static_finder_.static_s(); }

 private:
  DriveSink& out_;
  ImportCounts counts_;
  std::optional<double> last_gnss_t_, last_reference_t_, last_odometer_t_;
  std::vector<double> first_intervals_;
  StaticPeriodFinder static_finder_;
};

// Runs f (which hands records to a CheckedImport); a record it refuses becomes an error of the
// source's current line.
template <class F>
void deliver(const TextSource& source, F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    source.fail(e.what());
  }
}

}  // namespace ldvrig::nav
