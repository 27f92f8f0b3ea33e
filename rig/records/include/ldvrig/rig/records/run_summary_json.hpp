#pragma once
// A run of the results database as JSON: what `results list --json` prints and the station
// server's GET /api/runs answers (docs/results.md gives the fields).
#include <nlohmann/json.hpp>

#include "ldvrig/rig/records/result_store.hpp"

namespace ldvrig::rig {

nlohmann::json run_summary_json(const RunSummary& run);

}  // namespace ldvrig::rig
