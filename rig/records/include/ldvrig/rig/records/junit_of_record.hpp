#pragma once
// A test record (record.json of a FAT or a checkout) as a JUnit suite: one testcase per
// measurement (classname "KIND.PHASE", its phase's time), one per phase that took none (its
// outcome: a SKIP as skipped with the reason, an ERROR as error), an error where a phase that took
// measurements ended in an error, and last the run's verdict ("KIND", "outcome"): a FAIL as failure,
// ERROR, TIMEOUT and ABORTED as errors of that type with why the run ended so. MARGINAL
// measurements pass (the suite's output lists them).
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "ldvrig/rig/records/junit_report.hpp"

namespace ldvrig::rig {

// files: what the run left (the record, the report, the calibration) as the user named them, for
// system-out and its attachment lines; those that do not exist are left out.
JUnitSuite junit_of_record(const nlohmann::json& record, const std::vector<std::filesystem::path>& files);

}  // namespace ldvrig::rig
