#include "ldvrig/nav/importers/checked_import.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <stdexcept>

#include "ldvrig/nav/drive_files/record_format.hpp"

namespace ldvrig::nav {

namespace {

constexpr std::size_t kIntervalsForTheMedian = 1000;

// A time as an error shows it: to the microsecond of a week's seconds, and no further.
std::string time_text(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", t);
  return text;
}

// The record written out and read back as its file's reader would: a value its format refuses
// (a latitude beyond 90 deg, a negative sigma) is refused here.
template <class Record>
void check_as_read(const Record& r) {
  using Format = RecordFormat<Record>;
  std::array<double, Format::kColumns.size()> values{};
  Format::to(r, values);
  for (const double v : values)
    if (!std::isfinite(v)) throw std::invalid_argument("a value that is not finite");
  (void)Format::from(values);
}

void check_increasing(std::optional<double>& last, double t, const char* what) {
  if (last && !(t > *last))
    throw std::invalid_argument(std::string(what) + " time goes backwards or repeats: t = " + time_text(t) + " after " + time_text(*last) +
                                " (a clock jump)");
  last = t;
}

}  // namespace

void CheckedImport::imu(const ImuSample& s) {
  check_as_read(s);
  const std::optional<double> before = counts_.last_imu_t;
  check_increasing(counts_.last_imu_t, s.t, "IMU");
  if (before) {
    const double dt = s.t - *before;
    if (const std::string e = RecordFormat<ImuSample>::step_error(dt, s); !e.empty()) throw std::invalid_argument(e);
    if (first_intervals_.size() < kIntervalsForTheMedian) first_intervals_.push_back(dt);
  } else {
    counts_.first_imu_t = s.t;
  }
  ++counts_.imu;
  static_finder_.add(s);
  out_.imu(s);
}

void CheckedImport::ldv(const LdvSample& s) { out_.ldv(s); }

void CheckedImport::gnss(const GnssFix& f) {
  check_as_read(f);
  check_increasing(last_gnss_t_, f.t, "GNSS");
  ++counts_.gnss;
  out_.gnss(f);
}

void CheckedImport::truth(const TruthSample& s) {
  check_as_read(s);
  check_increasing(last_reference_t_, s.t, "reference");
  ++counts_.reference;
  out_.truth(s);
}

void CheckedImport::odometer(const OdometerSample& s) {
  check_as_read(s);
  check_increasing(last_odometer_t_, s.t, "odometer");
  ++counts_.odometer;
  if (!counts_.first_odometer_t) counts_.first_odometer_t = s.t;
  counts_.last_odometer_t = s.t;
  out_.odometer(s);
}

std::optional<double> CheckedImport::imu_interval_s() const {
  if (first_intervals_.empty()) return std::nullopt;
  std::vector<double> v = first_intervals_;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace ldvrig::nav
