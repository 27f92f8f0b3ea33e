// ldvrig: the bench and navigation toolkit of the 2D laser Doppler velocimeter.
// Exit codes: 0 pass (or done), 1 fail, 2 error (could not complete), 3 aborted.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>

#include "commands.hpp"
#include "did_you_mean.hpp"
#include "hidden_passwords.hpp"
#include "ldvrig/rig/bench/interrupt.hpp"
#include "ldvrig/rig/files/utf8.hpp"
#include "ldvrig/version.hpp"

namespace {

// An emulated LDV (--sim of the ldv, fat, checkout and station commands) needs umockdev's preload: run ldvrig
// again under umockdev-wrapper, once (LDVRIG_UNDER_UMOCKDEV marks the second run).
void run_under_umockdev_if_emulating_usb(int argc, char** argv) {
  if (std::getenv("LDVRIG_UNDER_UMOCKDEV") != nullptr) return;
  bool usb = false, sim = false;
  for (int i = 1; i < argc; ++i) {
    for (const char* command : {"ldv", "fat", "checkout", "station", "serve"}) usb = usb || std::strcmp(argv[i], command) == 0;
    sim = sim || std::strcmp(argv[i], "--sim") == 0;
  }
  if (!usb || !sim) return;
  setenv("LDVRIG_UNDER_UMOCKDEV", "1", 1);
  char self[4096] = {};
  if (readlink("/proc/self/exe", self, sizeof self - 1) <= 0) std::snprintf(self, sizeof self, "%s", argv[0]);
  std::vector<char*> args{const_cast<char*>("umockdev-wrapper"), self};
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execvp(args[0], args.data());
  std::fprintf(stderr, "ldvrig: error: --sim emulates the LDV under umockdev, but umockdev-wrapper cannot be run (%s): "
               "install Debian's umockdev (scripts/install-deps.sh)\n", std::strerror(errno));
  std::exit(2);
}

}  // namespace

// Every argument reaches a record (the command line, the operator, the serial): one that is not
// UTF-8 is refused here, naming its option, before any work or any row in a database.
void refuse_arguments_that_are_not_utf8(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (ldvrig::rig::is_valid_utf8(arg)) continue;
    std::string option = arg.starts_with("--") ? std::string(arg.substr(0, arg.find('='))) : "";
    if (option.empty() && i > 1 && std::string_view(argv[i - 1]).starts_with("-")) option = argv[i - 1];
    std::fprintf(stderr, "ldvrig: error: %s is not valid UTF-8 text (argument %d); give it in UTF-8\n",
                 option.empty() ? "an argument" : option.c_str(), i);
    std::exit(2);
  }
}

int main(int argc, char** argv) {
  refuse_arguments_that_are_not_utf8(argc, argv);
  const std::vector<std::string> args = ldvrig::app::hide_passwords(argc, argv);  // argv, ps and records: none
  run_under_umockdev_if_emulating_usb(argc, argv);
  ldvrig::app::GlobalOptions global;
  for (int i = 0; i < argc; ++i) global.command_line += (i ? " " : "") + std::string(argv[i]);

  CLI::App app{
      "ldvrig: hardware-in-the-loop bench and navigation toolkit for a 2D laser Doppler velocimeter.\n"
      "Simulates drives; pure inertial navigation, the DGPS-aided Kalman calibration of the LDV and dead\n"
      "reckoning after Wang Qi et al. (2018); drives the bench's stage and belt over Modbus and captures the LDV over\n"
      "USB, real or simulated.\n"
      "Exit codes: 0 done or pass, 1 fail, 2 error, 3 aborted."};
  app.name("ldvrig");  // the usage lines name the program
  app.set_version_flag("--version", std::string(ldvrig::kVersion) + " (" + ldvrig::kGitCommit +
                                        (ldvrig::kGitDirty ? ", dirty" : "") + ")");
  app.add_flag("-q,--quiet", global.quiet, "No progress bars");
  app.require_subcommand(1);
  app.fallthrough();
  ldvrig::app::add_sim_drive_command(app, global);
  ldvrig::app::add_import_command(app, global);
  ldvrig::app::add_ins_command(app, global);
  ldvrig::app::add_dr_command(app, global);
  ldvrig::app::add_calibrate_command(app, global);
  ldvrig::app::add_paper_command(app, global);
  ldvrig::app::add_stage_command(app, global);
  ldvrig::app::add_belt_command(app, global);
  ldvrig::app::add_bench_command(app, global);
  ldvrig::app::add_modbus_command(app, global);
  ldvrig::app::add_station_command(app, global);
  ldvrig::app::add_sim_bench_command(app, global);
  ldvrig::app::add_ldv_command(app, global);
  ldvrig::app::add_fat_command(app, global);
  ldvrig::app::add_checkout_command(app, global);
  ldvrig::app::add_results_command(app, global);
  ldvrig::app::add_plan_command(app, global);
  ldvrig::app::add_navigate_command(app, global);
  ldvrig::app::add_serve_command(app, global);

  ldvrig::rig::install_interrupt_handlers();
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend() - 1);  // CLI11's order, without the program
    app.parse(reversed);
  } catch (const ldvrig::rig::Aborted& e) {
    std::fprintf(stderr, "ldvrig: aborted: %s; the bench, where one was in use, was brought to rest, and no output was left half-written\n", e.what());
    return 3;
  } catch (const ldvrig::app::ProcedureOutcome& o) {
    return o.exit_code;
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    std::fputs(ldvrig::app::did_you_mean(app).c_str(), stderr);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ldvrig: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
