#include "ldvrig/rig/records/run_summary_json.hpp"

namespace ldvrig::rig {

nlohmann::json run_summary_json(const RunSummary& r) {
  return {{"id", r.info.id}, {"kind", r.info.kind}, {"dut_serial", r.info.dut_serial}, {"station_id", r.info.station_id},
          {"operator", r.info.operator_name}, {"started", r.info.started}, {"ended", r.ended},
          {"outcome", r.outcome.empty() ? "(running or interrupted)" : r.outcome}, {"ended_because", r.ended_because},
          {"record", r.info.record_path}, {"plan", r.info.plan}, {"limits", r.info.limits},
          {"plan_sha256", r.info.plan_sha256}, {"limits_sha256", r.info.limits_sha256}, {"simulated", r.info.simulated},
          {"attempt", r.info.attempt > 0 ? nlohmann::json(r.info.attempt) : nlohmann::json(nullptr)},
          {"synced_to", r.synced_to}};
}

}  // namespace ldvrig::rig
