// ldvrig plan: choose the bench poses that reach a target sigma for dtheta1 and dtheta2 in the
// least bench time, and write them as a plan file (the checkout's plan is made this way).
#include <fmt/format.h>

#include <numbers>

#include "commands.hpp"
#include "finite_checks.hpp"
#include "ldvrig/rig/procedures/bench_plan_file.hpp"

namespace ldvrig::app {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

struct PlanArgs {
  double target_deg = 0.002, max_tilt_deg = 10, max_rot_deg = 15, max_speed_mps = 2.0;
  unsigned rate_hz = 1000;
  std::optional<std::filesystem::path> out, evaluate;
  nav::BenchDynamics dynamics;
};
}  // namespace

void add_plan_command(CLI::App& app, const GlobalOptions&) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "Plan bench poses that reach --target-sigma-deg (Cramer-Rao) for dtheta1 and dtheta2 in the least bench\n"
              "time, given the stage's and the belt's dynamics; writes a plan file for ldvrig checkout --plan. With\n"
              "--evaluate PLAN: the bench time and Cramer-Rao bound of an existing plan.");
  cmd->add_option("--target-sigma-deg", a->target_deg, "Target 1-sigma of dtheta1 and dtheta2")->capture_default_str()->check(kFinitePositive);
  cmd->add_option("--max-tilt-deg", a->max_tilt_deg, "Largest tilt to use")->capture_default_str();
  cmd->add_option("--max-rot-deg", a->max_rot_deg, "Largest rotation to use")->capture_default_str();
  cmd->add_option("--max-speed-mps", a->max_speed_mps, "Largest belt speed to use")->capture_default_str();
  cmd->add_option("--rate-hz", a->rate_hz, "LDV output rate")->capture_default_str();
  cmd->add_option("--probe-noise-mps", a->dynamics.probe_noise_mps, "Noise of one LDV frame")->capture_default_str();
  auto* out = cmd->add_option("--out", a->out, "Plan file to write (TOML)");
  auto* evaluate = cmd->add_option("--evaluate", a->evaluate, "Instead: the bench time and Cramer-Rao bound of this plan file")
                       ->check(CLI::ExistingFile);
  out->excludes(evaluate);
  cmd->callback([a] {
    a->dynamics.rate_hz = a->rate_hz;
    if (a->evaluate) {
      const rig::BenchPlan plan = rig::BenchPlan::load(*a->evaluate);
      a->dynamics.rate_hz = plan.rate_hz;
      std::vector<nav::PlanPose> moving;
      for (const nav::PlanPose& p : plan.poses)
        if (p.pose.belt_speed_mps != 0.0) moving.push_back(p);
      const nav::BenchParameters design{};
      const Eigen::VectorXd crb = nav::bench_cramer_rao(nav::expected_observations(moving, design, a->dynamics), design);
      fmt::print("{}: {} poses, {:.1f} s of bench time for the poses; Cramer-Rao sigma {:.5f} deg (dtheta1), {:.5f} deg (dtheta2), "
                 "{:.2e} (scale), {:.4f} deg (yaw offset), from the probe noise ({} m/s per frame at {} Hz) and the belt "
                 "encoder's ({} m/s per reading at {} Hz), common to both probes\n",
                 a->evaluate->string(), plan.poses.size(), nav::plan_time(plan.poses, a->dynamics), crb[0] / kDeg, crb[1] / kDeg,
                 crb[2], crb[3] / kDeg, a->dynamics.probe_noise_mps, plan.rate_hz, a->dynamics.belt_encoder_noise_mps,
                 a->dynamics.encoder_rate_hz);
      return;
    }
    if (!a->out) throw CLI::RequiredError("--out");
    const nav::PlannedPoses p = nav::plan_for_sigma(a->target_deg * kDeg, a->dynamics, {}, a->max_tilt_deg * kDeg,
                                                    a->max_rot_deg * kDeg, a->max_speed_mps);
    rig::BenchPlan plan;
    plan.name = "ldv-checkout";
    plan.version = "1.0";
    plan.rate_hz = a->rate_hz;
    plan.poses = p.poses;
    plan.save(*a->out, fmt::format("Made by `ldvrig plan --target-sigma-deg {}`: {} poses, {:.1f} s of bench time, Cramer-Rao sigma "
                                  "{:.5f} / {:.5f} deg for dtheta1 / dtheta2",
                                  a->target_deg, p.poses.size(), p.bench_time_s, p.sigma_dtheta1 / kDeg, p.sigma_dtheta2 / kDeg));
    fmt::print("{} poses, {:.1f} s of bench time; Cramer-Rao sigma {:.5f} deg (dtheta1), {:.5f} deg (dtheta2)\n", p.poses.size(),
               p.bench_time_s, p.sigma_dtheta1 / kDeg, p.sigma_dtheta2 / kDeg);
    for (const nav::PlanPose& pose : p.poses)
      fmt::print("  belt {:+5.2f} m/s  tilt {:+6.2f} deg  rotation {:+6.2f} deg  dwell {:.1f} s\n", pose.pose.belt_speed_mps,
                 pose.pose.tilt_rad / kDeg, pose.pose.rotation_rad / kDeg, pose.dwell_s);
    fmt::print("plan: {}\n", a->out->string());
  });
}

}  // namespace ldvrig::app
