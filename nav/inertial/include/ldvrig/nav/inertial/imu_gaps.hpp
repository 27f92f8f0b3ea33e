#pragma once
// Gaps in the IMU stream: an interval longer than 1.5 nominal ones (rates_hz.imu) is a gap.
//
// A row of imu.csv holds the increments over one nominal interval ending at its time. A logger
// that drops rows loses their increments (the next row covers its own interval only); an IMU that
// skips outputs accumulates them (the next row covers the whole gap). The two are told apart by
// the velocity increment, whose size is the specific force (about g) times the time it covers:
// about one interval's worth in the first case, the gap's in the second.
//
// Every gap is bridged with samples at the nominal spacing: lost increments interpolated linearly
// in rate between the rows on either side, an accumulated one divided evenly. Up to
// max_bridged_s (0.1 s: ten samples at 100 Hz) that is all; a longer gap also ends a segment: the
// navigator is told (Navigator::imu_gap) and reopens what the interpolation cannot know.
#include <cstddef>
#include <optional>
#include <vector>

#include "ldvrig/nav/earth/nav_state.hpp"

namespace ldvrig::nav {

struct ImuGap {
  double start_t = 0.0;   // s, the last sample before the gap
  double length_s = 0.0;  // s, the interval minus one nominal interval: the time no row covers
  bool accumulated = false;  // the row after it held the increments over the whole gap
  bool long_gap = false;     // beyond max_bridged_s: a segment ends
};

struct ImuGapSummary {
  double nominal_interval_s = 0.0;
  double max_bridged_s = 0.0;
  std::size_t gaps = 0, long_gaps = 0, accumulated = 0;
  double longest_s = 0.0, total_s = 0.0;
};

class ImuGapBridge {
 public:
  static constexpr double kGapFactor = 1.5;        // an interval beyond this many nominal ones is a gap
  static constexpr double kDefaultMaxBridgedS = 0.1;

  ImuGapBridge(double nominal_interval_s, double max_bridged_s = kDefaultMaxBridgedS);

  // The samples to navigate with, in order, for one sample as read: the bridge's, then s (or, for
  // an accumulated gap, its last share). The gap before s, if there was one.
  std::optional<ImuGap> feed(const ImuSample& s, std::vector<ImuSample>& out);

  const ImuGapSummary& summary() const { return summary_; }

 private:
  ImuGapSummary summary_;
  std::optional<ImuSample> prev_;
};

// The nominal interval of a stream from its first samples: the median of their intervals (a drive
// without rates_hz.imu).
double median_interval_s(const std::vector<ImuSample>& samples);

}  // namespace ldvrig::nav
