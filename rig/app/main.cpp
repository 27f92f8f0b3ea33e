// ldvrig: the bench and navigation toolkit of the 2D laser Doppler velocimeter.
// Exit codes: 0 pass (or done), 1 fail, 2 error (could not complete), 3 aborted.
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "ldvrig/rig/interrupt.hpp"
#include "ldvrig/version.hpp"

int main(int argc, char** argv) {
  ldvrig::app::GlobalOptions global;
  for (int i = 0; i < argc; ++i) global.command_line += (i ? " " : "") + std::string(argv[i]);

  CLI::App app{
      "ldvrig: hardware-in-the-loop bench and navigation toolkit for a 2D laser Doppler velocimeter.\n"
      "Simulates drives; pure inertial navigation, the DGPS-aided Kalman calibration of the LDV and dead\n"
      "reckoning after Wang Qi et al. (2018); drives the bench's stage and belt over Modbus, real or simulated.\n"
      "Exit codes: 0 done or pass, 1 fail, 2 error, 3 aborted."};
  app.set_version_flag("--version", std::string(ldvrig::kVersion) + " (" + ldvrig::kGitCommit +
                                        (ldvrig::kGitDirty ? ", dirty" : "") + ")");
  app.add_flag("-q,--quiet", global.quiet, "No progress bars");
  app.require_subcommand(1);
  app.fallthrough();
  ldvrig::app::add_sim_drive_command(app, global);
  ldvrig::app::add_ins_command(app, global);
  ldvrig::app::add_dr_command(app, global);
  ldvrig::app::add_calibrate_command(app, global);
  ldvrig::app::add_paper_command(app, global);
  ldvrig::app::add_stage_command(app, global);
  ldvrig::app::add_belt_command(app, global);
  ldvrig::app::add_sim_bench_command(app, global);

  ldvrig::rig::install_interrupt_handlers();
  try {
    app.parse(argc, argv);
  } catch (const ldvrig::rig::Aborted& e) {
    std::fprintf(stderr, "ldvrig: aborted: %s; the belt and the stage were stopped\n", e.what());
    return 3;
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldvrig: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
