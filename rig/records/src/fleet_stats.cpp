#include "ldvrig/rig/records/fleet_stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>

namespace ldvrig::rig {

namespace {

// mean and sample standard deviation (n - 1)
std::pair<double, double> mean_and_sd(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  const double mean = sum / static_cast<double>(values.size());
  double ss = 0;
  for (double v : values) ss += (v - mean) * (v - mean);
  return {mean, values.size() > 1 ? std::sqrt(ss / static_cast<double>(values.size() - 1)) : 0.0};
}

void add_capability(MeasurementStats& s, const std::vector<double>& values) {
  s.capability_count = values.size();
  if (values.size() < kMinCapabilityValues || !(s.low || s.high)) return;
  const auto [mean, sd] = mean_and_sd(values);
  if (!(sd > 0)) return;
  double margin = std::numeric_limits<double>::infinity();
  if (s.high) margin = std::min(margin, *s.high - mean);
  if (s.low) margin = std::min(margin, mean - *s.low);
  const double cpk = margin / (3.0 * sd), n = static_cast<double>(values.size());
  const double half = 1.96 * std::sqrt(1.0 / (9.0 * n) + cpk * cpk / (2.0 * (n - 1.0)));
  s.cpk = cpk;
  s.cpk_low = cpk - half;
  s.cpk_high = cpk + half;
}

MeasurementStats stats_of(const std::string& name, const std::vector<std::pair<const FleetRun*, const Measurement*>>& taken,
                          const std::set<const FleetRun*>& first_attempts) {
  MeasurementStats s;
  s.name = name;
  std::vector<double> values, capability;
  for (const auto& [run, m] : taken) {
    ++s.limits_versions[versioned_label(run->run.info.limits, run->run.info.limits_sha256)];
    if (!m->value) continue;
    values.push_back(*m->value);
    if (first_attempts.contains(run)) capability.push_back(*m->value);
  }
  const Measurement& latest = *taken.back().second;
  s.unit = latest.unit;
  s.low = latest.low;
  s.high = latest.high;
  for (const auto& [run, m] : taken) s.limits_differ = s.limits_differ || m->low != s.low || m->high != s.high;
  s.count = values.size();
  if (values.empty()) return s;
  std::tie(s.mean, s.sd) = mean_and_sd(values);
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  add_capability(s, capability);
  return s;
}

// Each DUT's first run of each kind that ended with a verdict (PASS or FAIL); runs oldest first.
std::set<const FleetRun*> first_attempts_of(const std::vector<FleetRun>& runs) {
  std::set<std::pair<std::string, std::string>> seen;  // (serial, kind)
  std::set<const FleetRun*> first;
  for (const FleetRun& r : runs) {
    if (r.run.outcome != "PASS" && r.run.outcome != "FAIL") continue;
    if (seen.insert({r.run.info.dut_serial, r.run.info.kind}).second) first.insert(&r);
  }
  return first;
}

// Each run's attempt: as the database numbered it, else its place among the DUT's runs of the kind
// that were not ABORTED (runs oldest first).
std::map<const FleetRun*, int> attempts_of(const std::vector<FleetRun>& runs) {
  std::map<std::pair<std::string, std::string>, int> seen;  // (serial, kind): runs counted
  std::map<const FleetRun*, int> attempt;
  for (const FleetRun& r : runs) {
    int& n = seen[{r.run.info.dut_serial, r.run.info.kind}];
    attempt[&r] = r.run.info.attempt > 0 ? r.run.info.attempt : n + 1;
    if (r.run.outcome != "ABORTED") ++n;
  }
  return attempt;
}

// The yield rows of one grouping: key_of gives a run's group.
template <class KeyOf>
void add_yields(const std::string& by, const std::vector<FleetRun>& runs, const std::map<const FleetRun*, int>& attempts, KeyOf key_of,
                std::vector<YieldRow>& out) {
  std::map<std::pair<std::string, std::string>, std::vector<const FleetRun*>> groups;  // (key, kind): runs, oldest first
  for (const FleetRun& r : runs) groups[{key_of(r), r.run.info.kind}].push_back(&r);
  for (const auto& [key, members] : groups) {
    YieldRow row{by, key.first, key.second};
    std::map<std::string, bool> last_passed;       // serial: its last judged run in the group passed
    std::map<std::string, bool> first_attempt;     // serial: its attempt 1 in the group passed
    for (const FleetRun* r : members) {
      if (r->run.outcome == "ABORTED") {
        ++row.aborted;
        continue;
      }
      ++row.runs;
      const bool pass = r->run.outcome == "PASS";
      const int attempt = attempts.at(r);
      last_passed[r->run.info.dut_serial] = pass;
      if (attempt == 1) first_attempt.try_emplace(r->run.info.dut_serial, pass);
      if (attempt > 1) ++row.retests;
    }
    row.duts = last_passed.size();
    row.first_attempts = first_attempt.size();
    for (const auto& [serial, pass] : first_attempt) row.first_pass += pass ? 1 : 0;
    for (const auto& [serial, pass] : last_passed) row.final_pass += pass ? 1 : 0;
    out.push_back(row);
  }
}

}  // namespace

std::string capability_text(const MeasurementStats& s) {
  if (s.cpk) return fmt::format("{:.2f} [{:.2f}, {:.2f}]", *s.cpk, *s.cpk_low, *s.cpk_high);
  if (s.capability_count < kMinCapabilityValues) return fmt::format("n < {}", kMinCapabilityValues);
  return "-";
}

std::vector<FleetRun> load_fleet(ResultStore& store, const RunFilter& filter) {
  std::vector<FleetRun> out;
  for (RunSummary& r : store.runs(filter)) {
    if (r.outcome.empty()) continue;
    FleetRun f{std::move(r), {}, {}};
    for (const PhaseRecord& p : store.phases(f.run.info.id)) {
      f.measurements.insert(f.measurements.end(), p.measurements.begin(), p.measurements.end());
      if (p.outcome == PhaseOutcome::kError && f.first_error.empty()) f.first_error = p.name + ": " + p.error;
    }
    out.push_back(std::move(f));
  }
  return out;
}

FleetStats fleet_stats(const std::vector<FleetRun>& runs) {
  FleetStats s;
  s.runs = runs.size();
  std::map<std::string, std::vector<std::pair<const FleetRun*, const Measurement*>>> by_name;
  for (const FleetRun& r : runs)
    for (const Measurement& m : r.measurements)
      if (m.outcome != MeasurementOutcome::kSkipped) by_name[m.name].emplace_back(&r, &m);
  const std::set<const FleetRun*> first_attempts = first_attempts_of(runs);
  for (const auto& [name, taken] : by_name) s.measurements.push_back(stats_of(name, taken, first_attempts));

  const std::map<const FleetRun*, int> attempts = attempts_of(runs);
  add_yields("all", runs, attempts, [](const FleetRun&) { return std::string("all"); }, s.yields);
  add_yields("station", runs, attempts, [](const FleetRun& r) { return r.run.info.station_id; }, s.yields);
  add_yields("plan", runs, attempts, [](const FleetRun& r) { return versioned_label(r.run.info.plan, r.run.info.plan_sha256); }, s.yields);
  add_yields("limits", runs, attempts, [](const FleetRun& r) { return versioned_label(r.run.info.limits, r.run.info.limits_sha256); }, s.yields);

  for (const FleetRun& r : runs) {
    if (r.run.outcome == "PASS") continue;
    FailedRun f{r.run, {}, r.run.ended_because.empty() ? r.first_error : r.run.ended_because};
    for (const Measurement& m : r.measurements)
      if (m.outcome == MeasurementOutcome::kFail || m.outcome == MeasurementOutcome::kUnset) f.failed.push_back(m);
    s.failures.push_back(std::move(f));
  }
  return s;
}

}  // namespace ldvrig::rig
