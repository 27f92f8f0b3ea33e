#pragma once
// One run of a procedure (FAT, checkout) as a sequence of phases with measurements judged against
// the limits file, kept as it goes: after every phase the JSON record is rewritten (atomically) and
// the phase goes into the result store in a transaction of its own. The record carries what a
// factory needs to trace the run months later (docs/procedures.md, "Records, database, report"): DUT, station, operator, times,
// software and commit, the limits file and its hash, the station configuration, every
// measurement, and the raw captures with their hashes.
#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ldvrig/rig/bench/bench_session.hpp"
#include "ldvrig/rig/records/result_store.hpp"
#include "ldvrig/rig/procedures/test_limits.hpp"

namespace ldvrig::rig {

struct Traceability {
  std::string dut_serial, dut_firmware, station_id, operator_name, command_line;
  std::string plan;  // "NAME VERSION" of the bench plan
  nlohmann::json plan_file;  // the plan as the record keeps it: file, name, version, sha256, content
  std::string run_id;  // given by the front end that announced it (the station server); empty: a new one
  nlohmann::json dut, station;  // identity and configuration as found
  nlohmann::json calibration;   // the calibration a checkout checks (null for a FAT)
  bool simulated = false;       // the station's devices are simulated: the record and the row say so
};

// What a run tells a front end as it goes (the station server's event stream): {"type":
// "phase_started"|"measurement"|"phase_ended", ...}, on the thread that runs the procedure.
using RunEventSink = std::function<void(const nlohmann::json& event)>;

class Phase {
 public:
  Phase(const std::string& name, const TestLimits& limits, const RunEventSink& events = {})
      : name_(name), limits_(limits), events_(events) {}
  // Judged against the limits file's entry of that name (which must exist).
  void measure(const std::string& name, double value);
  // Data of the phase for the record and the report; not judged.
  nlohmann::json& data() { return data_; }
  const std::vector<Measurement>& measurements() const { return measurements_; }

 private:
  std::string name_;
  const TestLimits& limits_;
  std::vector<std::string> judged_;
  RunEventSink events_;
  std::vector<Measurement> measurements_;
  nlohmann::json data_ = nlohmann::json::object();
};

class TestRun {
 public:
  // judged: every measurement the run must take; one not taken by the end is UNSET, and fails it.
  TestRun(std::string kind, Traceability trace, const TestLimits& limits, std::vector<std::string> judged, ResultStore& store,
          std::filesystem::path out_dir);

  // Where the run's events go (none by default).
  void set_event_sink(RunEventSink events) { events_ = std::move(events); }
  // Runs a phase. An exception in its body makes the phase ERROR; it is recorded and rethrown.
  void phase(const std::string& name, const std::function<void(Phase&)>& body);
  // Records a phase as SKIP, with the reason.
  void skip(const std::string& name, const std::string& reason);
  bool any_phase_failed() const;
  void add_capture(const std::filesystem::path& file, const std::string& what);
  // Notes in the record (which finish writes) what the encoders read as the run ends (belt speed,
  // axes' velocities), or why they could not be read; and the interlocks that tripped the run, if any did.
  void note_bench_at_end(BenchSession& bench);
  // Ends the run: its outcome from the phases, unless `ended_by` (ERROR, ABORTED) says otherwise,
  // with `why`; where nothing else ended it, the judged measurements never taken go into a last
  // phase, never_measured, as UNSET, which fails the run; a record that cannot be written makes it an ERROR and adds to `why`. The database
  // row is ended in every case.
  TestOutcome finish(std::optional<TestOutcome> ended_by, std::string& why);

  const std::string& id() const { return info_.id; }
  const nlohmann::json& record() const { return record_; }
  std::filesystem::path record_path() const { return out_dir_ / "record.json"; }
  const std::vector<Measurement>& measurements() const { return measurements_; }

 private:
  void write_record();
  // duration_s: the phase's time by the steady clock (started and ended are whole seconds).
  void record_phase(const PhaseRecord& rec, const nlohmann::json& data, double duration_s);
  void record_unset_measurements();

  void emit(const nlohmann::json& event) const {
    if (events_) events_(event);
  }

  std::chrono::steady_clock::time_point began_;
  RunInfo info_;
  const TestLimits& limits_;
  std::vector<std::string> judged_;
  RunEventSink events_;
  ResultStore& store_;
  std::filesystem::path out_dir_;
  nlohmann::json record_;
  std::vector<PhaseOutcome> outcomes_;
  std::vector<Measurement> measurements_;
};

// A plan or a limits file as the record keeps it: file, name, version, sha256 and the text itself.
nlohmann::json versioned_file_json(const VersionedFile& file);

// A measurement as the record, the results database's JSON and the event stream give it.
nlohmann::json measurement_json(const Measurement& m);

// UTC now as ISO 8601 ("2026-12-13T04:15:02Z").
std::string utc_now();

}  // namespace ldvrig::rig
