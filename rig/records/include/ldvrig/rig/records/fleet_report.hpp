#pragma once
// The fleet report: one self-contained HTML page (inline SVG, no script, no files beside it) over
// the runs of many stations: the yield over time and per station, plan and limits version; for
// each key measurement an individuals control chart (the values in time order, coloured by
// station, with the centre line, the control limits from the average moving range, and the
// limits), a histogram against the limits, and the stations compared, a station whose mean stands
// apart from the others' being named; the runs that failed, with what failed them.
#include <filesystem>
#include <string>
#include <vector>

#include "ldvrig/rig/records/fleet_stats.hpp"

namespace ldvrig::rig {

// The key measurements: those charted, where the runs have them.
const std::vector<std::string>& fleet_key_measurements();

// A station stands apart in a measurement when its values trend over its runs (the fixture drifts)
// or its mean is offset from the other stations': by more than these many standard errors.
constexpr double kStationTrendZ = 3.5;
constexpr double kStationOffsetZ = 4.0;

struct StationComparison {
  std::string station;
  std::size_t count = 0;
  double mean = 0, sd = 0;
  double offset_z = 0;  // (its mean - the others' median mean) / the standard error of that difference; 0 alone
  double trend_per_run = 0, trend_z = 0;  // over its runs in time order: Theil-Sen's slope, Spearman's rho * sqrt(n - 1)
  bool drifts() const { return std::abs(trend_z) > kStationTrendZ; }
  bool offset() const { return std::abs(offset_z) > kStationOffsetZ; }
  bool stands_apart() const { return drifts() || offset(); }
};
std::vector<StationComparison> compare_stations(const std::vector<FleetRun>& runs, const std::string& measurement);

// source: what the runs were read from (shown without a password), filter: the filters in words.
void write_fleet_report(const std::vector<FleetRun>& runs, const FleetStats& stats, const std::string& source,
                        const std::string& filter, const std::filesystem::path& file);

}  // namespace ldvrig::rig
