#include "ldvrig/rig/procedures/bench_plan_file.hpp"

#include <fstream>
#include <numbers>

#include <fmt/format.h>

#include "ldvrig/rig/files/toml_file.hpp"

namespace ldvrig::rig {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

BenchPlan BenchPlan::load(const std::filesystem::path& file) {
  const TomlReader r(file);
  BenchPlan p;
  p.read_identity(r, "plan");
  const int rate = r.integer("plan.rate_hz");
  if (rate < 1 || rate > 50000) r.fail("plan.rate_hz", "must be 1..50000");
  p.rate_hz = static_cast<std::uint32_t>(rate);
  const double dwell = r.positive("plan.dwell_s", 1.0);
  const toml::array* poses = r.at("poses").as_array();
  if (poses == nullptr || poses->empty()) r.fail("poses", "missing: a plan needs [[poses]]");
  for (std::size_t i = 0; i < poses->size(); ++i) {
    const std::string key = "poses[" + std::to_string(i) + "]";
    nav::PlanPose pose;
    pose.phase = r.text(key + ".phase");
    pose.pose.belt_speed_mps = r.number(key + ".speed_mps");
    pose.pose.tilt_rad = r.number(key + ".tilt_deg", 0.0) * kDeg;
    pose.pose.rotation_rad = r.number(key + ".rot_deg", 0.0) * kDeg;
    pose.dwell_s = r.positive(key + ".dwell_s", dwell);
    p.poses.push_back(pose);
  }
  if (r.at("dynamic")) {
    p.dynamic.amplitude_rad = r.positive("dynamic.amplitude_deg") * kDeg;
    p.dynamic.cycles = r.integer("dynamic.cycles");
    if (p.dynamic.cycles < 1 || p.dynamic.cycles > 100) r.fail("dynamic.cycles", "must be 1..100");
    p.dynamic.speed_mps = r.positive("dynamic.speed_mps");
  }
  return p;
}

void BenchPlan::save(const std::filesystem::path& to, const std::string& comment) const {
  std::ofstream out(to);
  out << "# " << comment << "\n[plan]\nname = \"" << name << "\"\nversion = \"" << version << "\"\nrate_hz = " << rate_hz << "\n";
  if (dynamic.cycles > 0)
    out << fmt::format("\n[dynamic]\namplitude_deg = {}\ncycles = {}\nspeed_mps = {}\n", dynamic.amplitude_rad / kDeg,
                       dynamic.cycles, dynamic.speed_mps);
  for (const nav::PlanPose& p : poses)
    out << fmt::format("\n[[poses]]\nphase = \"{}\"\nspeed_mps = {}\ntilt_deg = {}\nrot_deg = {}\ndwell_s = {}\n", p.phase,
                       p.pose.belt_speed_mps, p.pose.tilt_rad / kDeg, p.pose.rotation_rad / kDeg, p.dwell_s);
  if (!out) throw std::runtime_error(to.string() + ": cannot write");
}

std::vector<nav::PlanPose> BenchPlan::poses_of(const std::string& phase) const {
  std::vector<nav::PlanPose> out;
  for (const nav::PlanPose& p : poses)
    if (p.phase == phase) out.push_back(p);
  return out;
}

}  // namespace ldvrig::rig
