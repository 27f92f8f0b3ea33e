#pragma once
// DGPS/INS/LDV integrated navigation through DGPS outages: the calibration filter as the
// navigator (LDV parameters held at a calibration's, or estimated online), its solution the LDV's
// track, which the INS's attitude and the LDV carry through every outage. Outages are given (the
// filter then does not see the fixes inside them, though the evaluation does) or are the drive's
// own gaps; each is scored against the truth where the drive has it, else against the DGPS.
#include <optional>
#include <vector>

#include "ldvrig/nav/drive_files/drive_records.hpp"
#include "ldvrig/nav/velocity_aided/ldv_calibration.hpp"

namespace ldvrig::nav {

// The drive's own gaps: runs without a fix longer than min_gap_s.
std::vector<GnssOutage> gaps_in(const std::vector<GnssFix>& fixes, double min_gap_s);

// The filter of ldv_calibration.hpp on the fixes outside the outages, reporting the track.
NavigatorFactory integrated_navigator(const std::filesystem::path& drive_dir, const CalibrationOptions& navigation,
                                      const std::vector<GnssOutage>& outages, std::shared_ptr<CalibrationResult> result);

struct OutageScore {
  GnssOutage outage;
  double distance_m = 0.0;               // driven during the outage (truth, else DGPS)
  double max_horizontal_error_m = 0.0;   // over the outage and the first second after it
  double max_altitude_error_m = 0.0;
  double error_pct_distance = 0.0;       // max horizontal error over the distance, in %
  double start_horizontal_error_m = 0.0; // at its first reference epoch: the solution's error before it
  double end_horizontal_error_m = 0.0;   // at the outage's last reference epoch
  double end_error_pct_distance = 0.0;   // that over the distance, in %
  bool against_truth = false;
  std::size_t epochs = 0;                // reference epochs compared
};

// Scores each outage from the run's error series (1 s apart) and the references.
std::vector<OutageScore> score_outages(const NavRunResult& run, const DriveReferences& refs,
                                       const std::vector<GnssOutage>& outages);

}  // namespace ldvrig::nav
