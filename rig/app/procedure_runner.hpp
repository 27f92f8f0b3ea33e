#pragma once
// One run of the FAT or the checkout on a station, as `ldvrig fat`, `ldvrig checkout` and the
// station server (`ldvrig serve`) start it: the plan and limits checked before anything moves, the
// results database opened, the LDV and the bench opened, the procedure run to its end.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "ldvrig/rig/bench/station_config.hpp"
#include "ldvrig/rig/procedures/procedures.hpp"

namespace ldvrig::app {

struct ProcedureInputs {
  std::string kind;  // "fat" or "checkout"
  std::optional<std::string> serial;  // the LDV with this serial (needed when more than one is connected)
  std::filesystem::path plan, limits, out;
  std::optional<std::filesystem::path> calib;  // checkout: the stored calibration
  std::optional<rig::CalibrationAcceptance> accept_calibration;  // checkout: of another unit, accepted by name
  std::string db;                              // the station's results database
  std::string operator_name, command_line;
  std::optional<double> time_limit_s;
  bool allow_expired_station = false;
  std::string run_id;  // as announced (the station server); empty: a new one
  rig::BenchWait bench_wait;  // --wait-for-bench: how long to wait for the bench, in its queue
  rig::RunEventSink events;
  std::function<void(const std::string& ldv_serial)> ldv_opened = [](const std::string&) {};  // before the run begins
  std::function<void(double fraction, const std::string& doing)> progress = [](double, const std::string&) {};
};

// Runs it; throws (before any run begins) when the files, the database, the bench or the LDV refuse.
// The bench is taken (waited for, in.bench_wait) before the LDV is opened: a second run on the
// station waits for the first without holding its LDV.
rig::ProcedureResult run_procedure_on(const rig::StationConfig& station, const ProcedureInputs& in);

// The results databases of a station: the option where given, else the station file's [results]
// (a file name relative to the station file's folder), else `fallback`.
std::string station_database(const std::optional<std::string>& option, const std::string& in_station_file,
                             const rig::StationConfig& station, const std::string& fallback);

// After a run: its record is safe in the station's own database whatever the shared one does; a
// failed sync is a warning on stderr that gives the command to run later. Runs of a simulated bench
// are uploaded only with include_simulated.
void sync_after_run(const std::string& db, const std::string& shared, bool include_simulated);

}  // namespace ldvrig::app
