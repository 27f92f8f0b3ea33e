// make_fleet DB [--stations N] [--runs N] [--drifting S] [--seed N]: synthetic FAT runs of a fleet of
// stations into a results database (a SQLite file or a PostgreSQL name), for the fleet report's
// browser test and the screenshot in docs/results.md.
#include <CLI/CLI.hpp>

#include "ldvrig/rig/records/result_store.hpp"
#include "synthetic_fleet.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Synthetic FAT runs of a fleet of stations, into a results database"};
  std::string db;
  ldvrig::testing::FleetOptions o;
  app.add_option("db", db, "Results database (SQLite file or PostgreSQL name)")->required();
  app.add_option("--stations", o.stations)->check(CLI::Range(1, 8));
  app.add_option("--runs", o.runs_per_station, "Runs per station")->check(CLI::Range(1, 100000));
  app.add_option("--drifting", o.drifting_station, "The station (0-based) whose dtheta1 creeps; -1: none")->check(CLI::Range(-1, 7));
  app.add_option("--seed", o.seed);
  CLI11_PARSE(app, argc, argv);
  ldvrig::testing::write_fleet(*ldvrig::rig::open_result_store(db), o);
  return 0;
}
