#pragma once
// What a factory's quality engineer reads from the results of many stations: per measurement its
// spread and process capability against the limits in force, the yield per station, plan and
// limits version, and the runs that failed with what failed them.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ldvrig/rig/records/result_store.hpp"

namespace ldvrig::rig {

// A finished run with its measurements, in the order they were taken.
struct FleetRun {
  RunSummary run;
  std::vector<Measurement> measurements;
  std::string first_error;  // "PHASE: what went wrong" of its first phase that ended in ERROR
};

// The finished runs that pass the filter (unfinished ones have no verdict to count), oldest first.
std::vector<FleetRun> load_fleet(ResultStore& store, const RunFilter& filter);

inline constexpr std::size_t kMinCapabilityValues = 30;

struct MeasurementStats {
  std::string name, unit;
  std::size_t count = 0;  // runs with a value
  double mean = 0, sd = 0, min = 0, max = 0;  // sd: the sample's (n - 1)
  // The limits in force: those of the latest run that took the measurement.
  std::optional<double> low, high;
  // Process capability, from the first attempts of finished runs only (each DUT's first run of the
  // kind that ended PASS or FAIL: no retest, no ERROR, TIMEOUT or ABORTED run counts):
  // min(high - mean, mean - low) / (3 sd) of those values, over the sides that have a limit, with
  // its 95 % interval (Bissell's: Cpk -+ 1.96 sqrt(1/(9n) + Cpk^2/(2(n-1)))); none without a limit,
  // without spread, or below kMinCapabilityValues values, where a Cpk says nothing.
  std::size_t capability_count = 0;
  std::optional<double> cpk, cpk_low, cpk_high;
  std::map<std::string, std::size_t> limits_versions;  // versioned_label of the limits files: runs
  bool limits_differ = false;  // some runs were judged against other limits than those in force
};

// The capability as the stats and the fleet page print it: "1.45 [1.21, 1.69]" (the 95 % interval),
// "n < 30" (of first attempts) where there are too few values, "-" without a limit or a spread.
std::string capability_text(const MeasurementStats& s);

// The yields of a group (a station, a plan or a limits version, or all), from the runs with a
// verdict: ABORTED runs are left out (an aborted run is no test; they are counted apart), ERROR and
// TIMEOUT count as not passed. First-pass yield: of the DUTs whose first attempt (RunInfo::attempt
// 1) is in the group, those it passed; final yield: of the DUTs tested in the group, those whose
// last run in it passed; retest rate: of the group's runs, those that were a later attempt. A run
// of unknown attempt (0) takes its place among the DUT's runs loaded, by time.
struct YieldRow {
  std::string by;    // "station", "plan", "limits" or "all"
  std::string key;   // the station id, the plan's or the limits' versioned_label, or "all"
  std::string kind;  // fat or checkout
  std::size_t runs = 0, aborted = 0, duts = 0, first_attempts = 0, first_pass = 0, final_pass = 0, retests = 0;
  double first_pass_yield() const { return first_attempts ? static_cast<double>(first_pass) / static_cast<double>(first_attempts) : 0.0; }
  double final_yield() const { return duts ? static_cast<double>(final_pass) / static_cast<double>(duts) : 0.0; }
  double retest_rate() const { return runs ? static_cast<double>(retests) / static_cast<double>(runs) : 0.0; }
};

struct FailedRun {
  RunSummary run;
  std::vector<Measurement> failed;  // FAIL or UNSET: what failed it (empty for an ERROR with no verdict)
  std::string why;                  // ended_because, or the first phase error
};

struct FleetStats {
  std::size_t runs = 0;
  std::vector<MeasurementStats> measurements;  // by name
  std::vector<YieldRow> yields;
  std::vector<FailedRun> failures;  // oldest first
};

FleetStats fleet_stats(const std::vector<FleetRun>& runs);

}  // namespace ldvrig::rig
