// ldvrig stage ... and ldvrig belt ...: drive the bench's devices by hand, against a station
// configuration or the in-process simulated bench.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <numbers>
#include <thread>

#include "commands.hpp"
#include "finite_checks.hpp"
#include "bench_args.hpp"
#include "interlocks_json.hpp"
#include "ldvrig/base/monotonic_seconds.hpp"
#include "ldvrig/rig/bench/bench_session.hpp"
#include "ldvrig/rig/bench/interrupt.hpp"

namespace ldvrig::app {

namespace {
using namespace std::chrono_literals;
constexpr double kDeg = std::numbers::pi / 180.0;

nlohmann::json axis_json(const rig::AxisStatus& s) {
  return {{"position_deg", s.position_rad / kDeg}, {"velocity_deg_s", s.velocity_rad_s / kDeg}, {"enabled", s.enabled},
          {"homed", s.homed}, {"moving", s.moving}, {"in_position", s.in_position}, {"fault", s.fault},
          {"fault_code", s.fault_code}, {"fault_text", s.fault_text}};
}

// The axes, and the interlocks where the station has them.
void print_stage(rig::BenchSession& session, bool json) {
  rig::Stage& stage = session.stage();
  const rig::AxisStatus t = stage.status(rig::StageAxis::kTilt), r = stage.status(rig::StageAxis::kRotation);
  const nlohmann::json interlocks = interlocks_json(session);
  if (json) {
    fmt::print("{}\n", nlohmann::json{{"tilt", axis_json(t)}, {"rotation", axis_json(r)}, {"interlocks", interlocks}}.dump(2));
    return;
  }
  for (const auto& [name, s] : {std::pair{"tilt", t}, std::pair{"rotation", r}})
    fmt::print("{:<9} encoder {:+10.4f} deg  {:+8.3f} deg/s  {}{}{}{}{}\n", name, s.position_rad / kDeg, s.velocity_rad_s / kDeg,
               s.enabled ? "enabled " : "disabled ", s.homed ? "homed " : "not-homed ", s.moving ? "moving " : "",
               s.in_position ? "in-position " : "", s.fault ? fmt::format("FAULT ({})", s.fault_text) : "");
  if (interlocks.is_null()) return;
  std::string line;
  for (const nlohmann::json& i : interlocks["inputs"])
    line += fmt::format("{}{} {}", line.empty() ? "" : ", ", i["name"].get<std::string>(), i["holds"].get<bool>() ? "holds" : "OPEN");
  if (!interlocks["failure"].is_null()) line += " (the I/O module did not answer: " + interlocks["failure"].get<std::string>() + ")";
  fmt::print("{:<9} {}\n", "interlock", line);
}

void print_belt(rig::Belt& belt, bool json) {
  const rig::BeltStatus s = belt.status();
  if (json) {
    nlohmann::json j{{"speed_mps", s.speed_mps}, {"running", s.running}, {"at_speed", nullptr},
                     {"fault", s.fault}, {"fault_code", s.fault_code}, {"fault_text", s.fault_text}};
    if (s.at_speed) j["at_speed"] = *s.at_speed;
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("belt      encoder {:+8.4f} m/s  {}{}{}\n", s.speed_mps, s.running ? "running " : "stopped ",
             s.at_speed.value_or(false) ? "at-speed " : "", s.fault ? fmt::format("FAULT ({})", s.fault_text) : "");
}

using seconds = std::chrono::duration<double>;

void home_both(rig::BenchSession& s) {
  const rig::BenchWaits& w = s.config().waits;
  for (rig::StageAxis x : {rig::StageAxis::kTilt, rig::StageAxis::kRotation}) {
    s.stage().reset_fault(x);  // homing is how an operator recovers an axis after a fault
    s.stage().enable(x);
    s.stage().home(x);
  }
  s.stage().wait_both_settled(0.0, 0.0, w.settle_tolerance_deg * kDeg, seconds(w.settle_window_s), seconds(w.home_timeout_s));
}

void wait_belt(rig::BenchSession& s, double speed_mps) {
  const rig::BenchWaits& w = s.config().waits;
  s.belt().wait_at_speed(speed_mps, w.belt_band_mps, seconds(w.belt_window_s), seconds(w.belt_timeout_s));
}

// What "settled" means, for --help.
constexpr const char* kSettledStage =
    "Settled: both encoders stay within the tolerance (station [waits] settle_tolerance_deg, 0.001 deg by default) of\n"
    "their targets for settle_window_s (0.2 s), both axes watched at once, sampled every poll_period_s (0.02 s); the\n"
    "wait gives up after settle_timeout_s (60 s; homing: home_timeout_s, 30 s) and ends at once on a drive fault.";
constexpr const char* kSettledBelt =
    "At speed: the encoder stays within belt_band_mps (station [waits], 0.01 m/s by default) of the command for\n"
    "belt_window_s (0.2 s), sampled every poll_period_s (0.02 s); the wait gives up after belt_timeout_s (60 s)\n"
    "and ends at once on a drive fault.";

}  // namespace

void add_stage_command(CLI::App& app, const GlobalOptions&) {
  CLI::App* stage = app.add_subcommand("stage", "The tilt/rotation stage: status, home, move (encoder truth and flags)");
  stage->require_subcommand(1);

  auto sa = std::make_shared<BenchArgs>();
  CLI::App* status = stage->add_subcommand("status", "Print both axes' encoder position, velocity and flags");
  add_bench_options(status, *sa);
  status->callback([sa] { with_bench(*sa, rig::SessionMode::kReadOnly, [&](rig::BenchSession& s, bool) { print_stage(s, sa->json); }); });

  auto ha = std::make_shared<BenchArgs>();
  CLI::App* home = stage->add_subcommand(
      "home", std::string("Enable and home both axes (resetting a fault), and wait until they have settled at zero.\n") + kSettledStage);
  add_controlling_bench_options(home, *ha);
  home->callback([ha] {
    with_bench(*ha, rig::SessionMode::kControl, [&](rig::BenchSession& s, bool) {
      home_both(s);
      print_stage(s, ha->json);
    });
  });

  struct MoveArgs : BenchArgs {
    double tilt_deg = 0.0, rot_deg = 0.0, speed_deg_s = 10.0, accel_deg_s2 = 50.0;
    std::optional<double> tolerance_deg;
  };
  auto ma = std::make_shared<MoveArgs>();
  CLI::App* move = stage->add_subcommand(
      "move", std::string("Move both axes to absolute angles and wait until the encoders have settled; a target outside\n"
                          "the soft limits, or a speed or acceleration not above zero, is refused (exit 2, limit named)\n"
                          "before anything is sent, and so is a move of an axis that is not homed. With --sim the fresh\n"
                          "simulated stage is enabled and homed first.\n") + kSettledStage);
  add_controlling_bench_options(move, *ma);
  move->add_option("--tilt-deg", ma->tilt_deg, "Tilt target")->required();
  move->add_option("--rot-deg", ma->rot_deg, "Rotation target")->required();
  move->add_option("--speed-deg-s", ma->speed_deg_s, "Profile speed")->capture_default_str();
  move->add_option("--accel-deg-s2", ma->accel_deg_s2, "Profile acceleration")->capture_default_str();
  move->add_option("--tolerance-deg", ma->tolerance_deg, "Settled when both encoders stay this close (default: the station's settle_tolerance_deg)")
      ->check(kFinitePositive);
  move->callback([ma] {
    const std::pair<rig::StageAxis, double> goals[] = {{rig::StageAxis::kTilt, ma->tilt_deg * kDeg},
                                                       {rig::StageAxis::kRotation, ma->rot_deg * kDeg}};
    const double speed = ma->speed_deg_s * kDeg, accel = ma->accel_deg_s2 * kDeg;
    with_bench(
        *ma, rig::SessionMode::kControl,
        [&](rig::BenchSession& s, bool simulated) {
          if (simulated) home_both(s);
          for (const auto& [axis, goal] : goals) s.stage().move_to(axis, goal, speed, accel);
          const rig::BenchWaits& w = s.config().waits;
          s.stage().wait_both_settled(goals[0].second, goals[1].second, ma->tolerance_deg.value_or(w.settle_tolerance_deg) * kDeg,
                                      seconds(w.settle_window_s), seconds(w.settle_timeout_s));
          print_stage(s, ma->json);
        },
        [&](const rig::StationConfig& st) {  // both axes checked before either moves
          for (const auto& [axis, goal] : goals)
            rig::check_axis_move(axis == rig::StageAxis::kTilt ? st.tilt : st.rotation, axis, goal, speed, accel);
        });
  });

  struct JogArgs : BenchArgs {
    std::string axis;
    double deg = 0.0, speed_deg_s = 2.0, accel_deg_s2 = 20.0;
  };
  auto ja = std::make_shared<JogArgs>();
  CLI::App* jog = stage->add_subcommand(
      "jog", std::string("Move one axis by a small angle from where its encoder is (bring-up), at most 5 deg, and wait\n"
                         "until it has settled; refused (exit 2, nothing sent) where the end would leave the soft limits\n"
                         "or the axis is not homed.\n") + kSettledStage);
  add_controlling_bench_options(jog, *ja);
  jog->add_option("--axis", ja->axis, "tilt or rotation")->required()->check(CLI::IsMember({"tilt", "rotation"}));
  jog->add_option("--deg", ja->deg, "Relative angle, deg (signed)")->required()->check(finite_in(-5.0, 5.0));
  jog->add_option("--speed-deg-s", ja->speed_deg_s, "Profile speed")->capture_default_str()->check(kFinitePositive);
  jog->add_option("--accel-deg-s2", ja->accel_deg_s2, "Profile acceleration")->capture_default_str()->check(kFinitePositive);
  jog->callback([ja] {
    const rig::StageAxis axis = ja->axis == "tilt" ? rig::StageAxis::kTilt : rig::StageAxis::kRotation;
    with_bench(*ja, rig::SessionMode::kControl, [&](rig::BenchSession& s, bool simulated) {
      if (simulated) home_both(s);
      const double from = s.stage().encoder(axis), to = from + ja->deg * kDeg;
      const rig::AxisLimits& l = axis == rig::StageAxis::kTilt ? s.config().tilt : s.config().rotation;
      rig::check_axis_move(l, axis, to, ja->speed_deg_s * kDeg, ja->accel_deg_s2 * kDeg);  // before anything is sent
      s.stage().move_to(axis, to, ja->speed_deg_s * kDeg, ja->accel_deg_s2 * kDeg);
      const rig::BenchWaits& w = s.config().waits;
      s.stage().wait_settled(axis, to, w.settle_tolerance_deg * kDeg, seconds(w.settle_window_s), seconds(w.settle_timeout_s));
      print_stage(s, ja->json);
    });
  });
}

void add_belt_command(CLI::App& app, const GlobalOptions&) {
  CLI::App* belt = app.add_subcommand("belt", "The belt: run at a signed speed, stop, status (encoder truth and flags)");
  belt->require_subcommand(1);

  struct RunArgs : BenchArgs {
    double speed_mps = 0.0;
    std::optional<double> seconds;
  };
  auto ra = std::make_shared<RunArgs>();
  CLI::App* run = belt->add_subcommand(
      "run", std::string("Run the belt at a signed speed, wait until the encoder has settled there, and hold it there,\n"
                         "watched (the encoder read, the watchdog fed), until Ctrl-C or SIGTERM (exit 3) or --seconds\n"
                         "have passed (exit 0); then stop it and wait until it is at rest: the belt never runs unwatched.\n"
                         "Above the soft limit it is refused (exit 2, limit named) before anything is sent.\n") + kSettledBelt);
  add_controlling_bench_options(run, *ra);
  run->add_option("--speed-mps", ra->speed_mps, "Surface speed, m/s (negative runs backwards)")->required();
  run->add_option("--seconds", ra->seconds, "Hold the speed this long once settled, then stop (default: until Ctrl-C)")
      ->check(kFinitePositive);
  run->callback([ra] {
    with_bench(
        *ra, rig::SessionMode::kControl,
        [&](rig::BenchSession& s, bool) {
          s.belt().run(ra->speed_mps);
          wait_belt(s, ra->speed_mps);
          print_belt(s.belt(), ra->json);
          std::fflush(stdout);
          // Held and watched: the encoder read every poll period (a belt that stops answering, or
          // faults, ends the hold through the session's emergency path), Ctrl-C checked there too.
          const double poll_s = s.config().waits.poll_period_s, end = base::monotonic_seconds() + ra->seconds.value_or(1e300);
          while (base::monotonic_seconds() < end) {
            rig::throw_if_interrupted();
            s.belt().encoder_unless_faulted();
            std::this_thread::sleep_for(std::chrono::duration<double>(std::min(poll_s, std::max(0.0, end - base::monotonic_seconds()))));
          }
          s.belt().stop();
          wait_belt(s, 0.0);
          if (!ra->json) print_belt(s.belt(), false);  // --json: the one object, at speed
        },
        [&](const rig::StationConfig& st) { rig::check_belt_speed(st.belt_limits, ra->speed_mps); });
  });

  auto sa = std::make_shared<BenchArgs>();
  CLI::App* stop = belt->add_subcommand("stop", std::string("Stop the belt and wait until it is at rest.\n") + kSettledBelt);
  add_bench_options(stop, *sa);
  stop->callback([sa] {
    with_bench(*sa, rig::SessionMode::kStop, [&](rig::BenchSession& s, bool) {  // never refused by an open interlock
      s.belt().stop();
      wait_belt(s, 0.0);
      print_belt(s.belt(), sa->json);
    });
  });

  auto ta = std::make_shared<BenchArgs>();
  CLI::App* status = belt->add_subcommand("status", "Print the belt's encoder speed and flags");
  add_bench_options(status, *ta);
  status->callback([ta] { with_bench(*ta, rig::SessionMode::kReadOnly, [&](rig::BenchSession& s, bool) { print_belt(s.belt(), ta->json); }); });
}

}  // namespace ldvrig::app
