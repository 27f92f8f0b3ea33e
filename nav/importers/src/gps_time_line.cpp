#include "ldvrig/nav/importers/gps_time_line.hpp"

namespace ldvrig::nav {

double GpsTimeLine::from_week(int week, double seconds_of_week) {
  if (!week_) {
    week_ = week;
    first_seconds_ = seconds_of_week;
  }
  return static_cast<double>(week - *week_) * kSecondsPerGpsWeek + seconds_of_week;
}

double GpsTimeLine::WeeklessSource::from_seconds(double seconds_of_week) {
  constexpr double kHalfWeek = kSecondsPerGpsWeek / 2.0;
  if (!last_) {
    if (!line_.first_seconds_) {
      line_.week_ = 0;
      line_.first_seconds_ = seconds_of_week;
    } else if (seconds_of_week < *line_.first_seconds_ - kHalfWeek) {
      week_offset_s_ = kSecondsPerGpsWeek;
    }
  } else if (seconds_of_week < *last_ - kHalfWeek) {
    week_offset_s_ += kSecondsPerGpsWeek;
  }
  last_ = seconds_of_week;
  return week_offset_s_ + seconds_of_week;
}

}  // namespace ldvrig::nav
