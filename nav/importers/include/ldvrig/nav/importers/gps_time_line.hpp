#pragma once
// One time line for every source of an import: GPS seconds of the week of the first stamp read
// (the first IMU sample, where the IMU is read first), counting on past the week's end (604800 s)
// instead of starting again at 0, so that a drive over a week rollover keeps a time that increases.
#include <optional>

namespace ldvrig::nav {

inline constexpr double kSecondsPerGpsWeek = 604800.0;

class GpsTimeLine {
 public:
  // A record stamped with its GPS week and seconds of week (NovAtel). The first stamp fixes the
  // time line's week.
  double from_week(int week, double seconds_of_week);

  // One source's seconds of week without the week (KF-GINS): a source is in the time line's week
  // unless it starts more than half a week before the time line's first stamp (it is then in the
  // next week), and a stamp that drops by more than half a week from the one before it is in the
  // week after (a rollover); smaller drops are left for the caller to refuse as time going back.
  class WeeklessSource {
   public:
    explicit WeeklessSource(GpsTimeLine& line) : line_(line) {}
    double from_seconds(double seconds_of_week);

   private:
    GpsTimeLine& line_;
    std::optional<double> last_;
    double week_offset_s_ = 0.0;
  };

 private:
  friend class WeeklessSource;
  std::optional<int> week_;
  std::optional<double> first_seconds_;
};

}  // namespace ldvrig::nav
