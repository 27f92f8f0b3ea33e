#include "procedure_runner.hpp"

#include <fmt/format.h>

#include "commands.hpp"
#include "ldvrig/rig/bench/bench_session.hpp"
#include "ldvrig/rig/bench/certificates.hpp"
#include "ldvrig/rig/procedures/out_folder.hpp"
#include "ldvrig/rig/procedures/procedure_needs.hpp"
#include "ldvrig/rig/records/database_name.hpp"

namespace ldvrig::app {

namespace fw = firmware_iface;

rig::ProcedureResult run_procedure_on(const rig::StationConfig& station, const ProcedureInputs& in) {
  const rig::BenchPlan plan = rig::BenchPlan::load(in.plan);
  const rig::TestLimits limits = rig::TestLimits::load(in.limits);
  const bool fat = in.kind == "fat";
  rig::check_certificates(station, rig::utc_now(), in.allow_expired_station);
  // The files first: before the database, the LDV, the bench.
  rig::check_before_moving(fat ? rig::ProcedureNeeds::fat(plan) : rig::ProcedureNeeds::checkout(), plan, limits, station);
  rig::require_fresh_out_folder(in.out);
  const std::unique_ptr<rig::ResultStore> store = open_store_for_writing(in.db);
  rig::BenchSession session(station, rig::SessionMode::kControl, in.bench_wait);
  fw::UsbContext usb;
  fw::LdvDevice ldv(usb, in.serial);
  in.ldv_opened(ldv.identity().serial);
  rig::ProcedureSetup setup{session, ldv, plan, limits, *store, in.out, in.operator_name, in.command_line, in.time_limit_s,
                            in.allow_expired_station, in.accept_calibration, in.progress, in.run_id, in.events};
  return fat ? rig::run_fat(setup) : rig::run_checkout(setup, *in.calib);
}

std::string station_database(const std::optional<std::string>& option, const std::string& in_station_file,
                             const rig::StationConfig& station, const std::string& fallback) {
  if (option) return *option;
  if (in_station_file.empty()) return fallback;
  if (rig::is_postgres_name(in_station_file) || std::filesystem::path(in_station_file).is_absolute()) return in_station_file;
  return (station.file.parent_path() / in_station_file).string();
}

void sync_after_run(const std::string& db, const std::string& shared, bool include_simulated) {
  try {
    const rig::SyncReport r = sync_databases(db, shared, include_simulated, false);
    fmt::print("synced:   {} ({} run{} uploaded{})\n", rig::without_password(shared), r.uploaded, r.uploaded == 1 ? "" : "s",
               r.simulated ? fmt::format("; {} of a simulated bench left out: --include-simulated uploads them", r.simulated) : "");
  } catch (const std::exception& e) {
    fmt::print(stderr, "ldvrig: warning: the run is kept in {} but not synced to the shared database: {}\n"
                       "  ldvrig results sync --db {} --to {}{} uploads it later\n",
               shown_database(db), e.what(), shown_database(db), rig::without_password(shared), include_simulated ? " --include-simulated" : "");
  }
}

}  // namespace ldvrig::app
