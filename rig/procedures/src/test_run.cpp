#include "ldvrig/rig/procedures/test_run.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>

#include "ldvrig/base/utc_now.hpp"
#include "ldvrig/rig/files/json_file.hpp"
#include "ldvrig/rig/files/sha256_file.hpp"
#include "ldvrig/rig/records/run_id.hpp"

namespace ldvrig::rig {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

nlohmann::json optional_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

}  // namespace

nlohmann::json versioned_file_json(const VersionedFile& f) {
  return {{"file", std::filesystem::absolute(f.file).string()}, {"name", f.name}, {"version", f.version}, {"sha256", f.sha256},
          {"content", f.content}};
}

nlohmann::json measurement_json(const Measurement& m) {
  return {{"name", m.name}, {"phase", m.phase}, {"value", optional_json(m.value)}, {"unit", m.unit},
          {"low", optional_json(m.low)}, {"high", optional_json(m.high)}, {"outcome", to_string(m.outcome)}};
}

std::string utc_now() { return base::utc_now_text(); }

void Phase::measure(const std::string& name, double value) {
  const Limit& l = limits_.at(name);
  measurements_.push_back({name, l.unit, name_, value, l.low, l.high, judge(value, l)});
  if (events_) {
    nlohmann::json event = measurement_json(measurements_.back());
    event["type"] = "measurement";
    events_(event);
  }
}

TestRun::TestRun(std::string kind, Traceability trace, const TestLimits& limits, std::vector<std::string> judged, ResultStore& store,
                 std::filesystem::path out_dir)
    : began_(std::chrono::steady_clock::now()), limits_(limits), judged_(std::move(judged)), store_(store), out_dir_(std::move(out_dir)) {
  std::filesystem::create_directories(out_dir_);
  info_.kind = kind;
  info_.dut_serial = trace.dut_serial;
  info_.station_id = trace.station_id;
  info_.operator_name = trace.operator_name;
  info_.started = utc_now();
  info_.id = trace.run_id.empty() ? new_run_id(kind, trace.dut_serial) : trace.run_id;
  info_.software = software_json().dump();
  info_.record_path = std::filesystem::absolute(record_path()).string();
  info_.plan = trace.plan;
  info_.limits = limits.name + " " + limits.version;
  info_.plan_sha256 = trace.plan_file.is_object() ? trace.plan_file.value("sha256", "") : "";  // none without a plan file
  info_.limits_sha256 = limits.sha256;
  info_.simulated = trace.simulated;
  info_.attempt = store_.next_attempt(info_.dut_serial, kind);
  record_ = {{"format", "ldvrig-test-record"},
             {"format_version", 1},
             {"id", info_.id},
             {"kind", kind},
             {"simulated", trace.simulated},
             {"attempt", info_.attempt},
             {"outcome", nullptr},
             {"dut", {{"serial", trace.dut_serial}, {"firmware", trace.dut_firmware}, {"identity", trace.dut}}},
             {"station", {{"id", trace.station_id}, {"configuration", trace.station}}},
             {"operator", trace.operator_name},
             {"started", info_.started},
             {"ended", nullptr},
             {"software", software_json()},
             {"command_line", trace.command_line},
             {"plan", trace.plan_file},
             {"limits", versioned_file_json(limits)},
             {"calibration", trace.calibration},
             {"phases", nlohmann::json::array()},
             {"measurements", nlohmann::json::array()},
             {"captures", nlohmann::json::array()}};
  store_.begin_run(info_);
  try {
    write_record();
  } catch (const std::exception& e) {  // no record on disk: the row says why, rather than "(unfinished)"
    store_.end_run(info_.id, TestOutcome::kError, utc_now(), e.what());
    throw;
  }
}

void TestRun::write_record() { write_json_file(record_path(), record_); }

void TestRun::phase(const std::string& name, const std::function<void(Phase&)>& body) {
  PhaseRecord rec;
  rec.name = name;
  rec.started = utc_now();
  const auto began = std::chrono::steady_clock::now();
  emit({{"type", "phase_started"}, {"name", name}, {"started", rec.started}});
  Phase p(name, limits_, events_);
  std::exception_ptr error;
  try {
    body(p);
    rec.outcome = phase_outcome(p.measurements());
  } catch (const std::exception& e) {
    rec.outcome = PhaseOutcome::kError;
    rec.error = e.what();
    error = std::current_exception();
  }
  rec.ended = utc_now();
  rec.measurements = p.measurements();
  record_phase(rec, p.data(), seconds_since(began));
  if (error) std::rethrow_exception(error);
}

void TestRun::skip(const std::string& name, const std::string& reason) {
  record_phase({name, PhaseOutcome::kSkip, utc_now(), utc_now(), reason, {}}, nlohmann::json::object(), 0.0);
}

// Into the record, the store and the event stream, in that order.
void TestRun::record_phase(const PhaseRecord& rec, const nlohmann::json& data, double duration_s) {
  outcomes_.push_back(rec.outcome);
  nlohmann::json ms = nlohmann::json::array();
  for (const Measurement& m : rec.measurements) {
    ms.push_back(measurement_json(m));
    record_["measurements"].push_back(measurement_json(m));
    measurements_.push_back(m);
  }
  const nlohmann::json error = rec.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(rec.error);
  record_["phases"].push_back({{"name", rec.name}, {"outcome", to_string(rec.outcome)}, {"started", rec.started}, {"ended", rec.ended},
                               {"duration_s", duration_s}, {"error", error}, {"measurements", ms}, {"data", data}});
  store_.add_phase(info_.id, rec);
  write_record();
  emit({{"type", "phase_ended"}, {"name", rec.name}, {"outcome", to_string(rec.outcome)}, {"ended", rec.ended}, {"error", error}});
}

void TestRun::record_unset_measurements() {
  PhaseRecord rec{"never_measured", PhaseOutcome::kFail, utc_now(), utc_now(), "", {}};
  for (const std::string& name : judged_) {
    const bool taken = std::any_of(measurements_.begin(), measurements_.end(), [&](const Measurement& m) { return m.name == name; });
    if (taken) continue;
    const Limit& l = limits_.at(name);
    rec.measurements.push_back({name, l.unit, rec.name, std::nullopt, l.low, l.high, MeasurementOutcome::kUnset});
  }
  if (rec.measurements.empty()) return;
  emit({{"type", "phase_started"}, {"name", rec.name}, {"started", rec.started}});
  for (const Measurement& m : rec.measurements) {
    nlohmann::json event = measurement_json(m);
    event["type"] = "measurement";
    emit(event);
  }
  rec.error = std::to_string(rec.measurements.size()) + " judged measurement" + (rec.measurements.size() == 1 ? " was" : "s were") +
              " never taken: UNSET, which fails the run";
  record_phase(rec, nlohmann::json::object(), 0.0);
}

bool TestRun::any_phase_failed() const {
  return std::find(outcomes_.begin(), outcomes_.end(), PhaseOutcome::kFail) != outcomes_.end();
}

void TestRun::add_capture(const std::filesystem::path& file, const std::string& what) {
  const std::string name = std::filesystem::relative(file, out_dir_).string();
  if (!std::filesystem::is_regular_file(file)) {  // its write failed: the record says so, and names no hash
    record_["captures"].push_back({{"file", name}, {"what", what}, {"missing", "the capture could not be written"}});
  } else {
    record_["captures"].push_back({{"file", name}, {"what", what}, {"bytes", std::filesystem::file_size(file)},
                                   {"sha256", sha256_of_file(file)}});
  }
  write_record();
}

void TestRun::note_bench_at_end(BenchSession& bench) {
  try {
    record_["bench_at_end"] = {{"belt_mps", bench.belt().encoder()},
                               {"tilt_velocity_rad_s", bench.stage().status(StageAxis::kTilt).velocity_rad_s},
                               {"rotation_velocity_rad_s", bench.stage().status(StageAxis::kRotation).velocity_rad_s}};
  } catch (const std::exception& e) {
    record_["bench_at_end"] = {{"unreadable", e.what()}};
  }
  if (const std::optional<InterlockTrip> trip = bench.interlock_trip()) record_["interlock_trip"] = {{"open", trip->open}, {"at", trip->at}};
}

TestOutcome TestRun::finish(std::optional<TestOutcome> ended_by, std::string& why) {
  // A run that went to its end and left a judged measurement untaken fails; one that something
  // else ended keeps the phase that ended it last (its missing measurements are the ending's).
  if (!ended_by) {
    try {
      record_unset_measurements();
    } catch (const std::exception& e) {  // the record could not be written: the run is an ERROR, its row still ended
      ended_by = TestOutcome::kError;
      why += std::string(why.empty() ? "" : "; ") + e.what();
    }
  }
  TestOutcome outcome = ended_by ? *ended_by : test_outcome(outcomes_);
  const std::string ended = utc_now();
  record_["outcome"] = to_string(outcome);
  record_["ended"] = ended;
  record_["duration_s"] = seconds_since(began_);
  if (!why.empty()) record_["ended_because"] = why;
  // The database row is ended whatever happens to the record: a run is never left "(unfinished)"
  // because its disk filled.
  try {
    write_record();
  } catch (const std::exception& e) {
    outcome = TestOutcome::kError;
    why += std::string(why.empty() ? "" : "; ") + e.what();
  }
  store_.end_run(info_.id, outcome, ended, why);
  return outcome;
}

}  // namespace ldvrig::rig
