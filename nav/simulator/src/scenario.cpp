#include "ldvrig/nav/simulator/scenario.hpp"

#include <numbers>
#include <stdexcept>

namespace ldvrig::nav {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

// The outbound legs of the two long scenarios: town and country roads with turns, grades and a
// stop at a light. cruise_factor stretches the cruising segments, speed the driving speeds; both
// are solved so that the drive has the paper's length and duration.

// "paper": a winding road that comes back near the start after its farthest point, 7.9 km out,
// and turns round 4.1 km out: the geometry that the paper's Fig. 7a (236 m at 2.93 % of the
// farthest displacement) implies.
std::size_t paper_outbound(RouteBuilder& b, double speed, double cruise_factor) {
  const std::size_t first = b.size();
  const double k = cruise_factor;
  b.speed_to(12 * speed, 25).cruise(200 * k)
      .turn(-90, 14).cruise(150 * k)
      .grade_to(3, 8).cruise(150 * k).grade_to(0, 8)
      .speed_to(16 * speed, 20).cruise(250 * k)
      .turn(60, 12).cruise(200 * k)
      .speed_to(0, 20).stand(40)
      .speed_to(10 * speed, 18).turn(90, 15).cruise(150 * k)
      .grade_to(-2.5, 8).cruise(180 * k).grade_to(0, 8)
      .speed_to(14 * speed, 15).cruise(300 * k)
      .turn(75, 14).cruise(260 * k)
      .grade_to(2, 8).cruise(120 * k).grade_to(0, 8)
      .turn(45, 12).speed_to(18 * speed, 20).cruise(300 * k)
      .turn(60, 12).cruise(200 * k)
      .turn(-35, 12).cruise(150 * k)
      .speed_to(0, 25);
  return b.size() - first;
}

// "long": the first paper route, straighter, whose farthest point is 19.3 km out.
std::size_t long_outbound(RouteBuilder& b, double speed, double cruise_factor) {
  const std::size_t first = b.size();
  const double k = cruise_factor;
  b.speed_to(12 * speed, 25).cruise(240 * k)
      .turn(-90, 14).cruise(180 * k)
      .grade_to(3, 8).cruise(150 * k).grade_to(0, 8)
      .speed_to(16 * speed, 20).cruise(300 * k)
      .turn(35, 12).cruise(200 * k)
      .speed_to(0, 20).stand(40)
      .speed_to(10 * speed, 18).turn(90, 15).cruise(150 * k)
      .grade_to(-2.5, 8).cruise(180 * k).grade_to(0, 8)
      .speed_to(14 * speed, 15).cruise(320 * k)
      .turn(-60, 14).cruise(260 * k)
      .grade_to(2, 8).cruise(120 * k).grade_to(0, 8)
      .turn(-45, 12).speed_to(18 * speed, 20).cruise(350 * k)
      .speed_to(0, 25);
  return b.size() - first;
}

std::size_t short_outbound(RouteBuilder& b, double speed, double /*cruise_factor*/) {
  const std::size_t first = b.size();
  b.speed_to(10 * speed, 15).cruise(60)
      .turn(-90, 12).cruise(40)
      .grade_to(3, 6).cruise(30).grade_to(0, 6)
      .turn(45, 10).speed_to(14 * speed, 10).cruise(40)
      .speed_to(0, 15);
  return b.size() - first;
}

// Stop, let the load change, turn round at walking pace, stop again.
void turn_round(RouteBuilder& b, std::vector<LoadChange>& loads, double load_change_rad) {
  b.stand(30);
  loads.push_back({b.time() - 20.0, load_change_rad, 3.0});
  b.speed_to(3, 6).turn(180, 30).speed_to(0, 6).stand(30);
}

using Outbound = std::size_t (*)(RouteBuilder&, double speed, double cruise_factor);

ScenarioRoute out_and_back(const ScenarioConfig& c, Outbound outbound, double speed, double cruise_factor) {
  RouteBuilder b(c.initial_yaw_deg * kDeg);
  std::vector<LoadChange> loads;
  b.stand(c.static_s);
  const std::size_t first = b.size();
  const std::size_t n = outbound(b, speed, cruise_factor);
  turn_round(b, loads, c.load_change_deg * kDeg);
  b.back_along(first, n);
  b.stand(60);
  return {b.build(), loads};
}

}  // namespace

std::vector<std::string> scenario_names() { return {"paper", "long", "short", "straight"}; }

ScenarioConfig scenario_defaults(const std::string& name) {
  ScenarioConfig c;
  c.name = name;
  c.start = {28.2 * kDeg, 112.9 * kDeg, 50.0};
  // The paper's calibration results as the LDV's truth (ldv_model.hpp states the convention).
  c.ldv.truth = {-0.28691 * kDeg, -1.21587 * kDeg, 0.01007 * kDeg, 0.0};
  if (name == "paper" || name == "long") return c;
  if (name == "short") {
    c.static_s = 120.0;
    return c;
  }
  if (name == "straight") {
    c.static_s = 300.0;
    return c;
  }
  std::string known;
  for (const std::string& n : scenario_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown scenario '" + name + "' (known: " + known + ")");
}

void make_error_free(ScenarioConfig& c) {
  c.imu = {0.0, 0.0, 0.0, 0.0};
  c.ldv.truth = {};
  c.ldv.noise_mps = 0.0;
  c.ldv.dropout_fraction = 0.0;
  c.odometer.scale = c.odometer.slip_per_mps2 = c.odometer.noise_mps = c.odometer.quantum_mps = 0.0;
  c.gnss.sigma_horizontal_m = 0.0;
  c.gnss.sigma_up_m = 0.0;
  c.gnss.outlier_fraction = 0.0;
}

ScenarioRoute build_route(const ScenarioConfig& c) {
  if (c.name == "straight") {
    RouteBuilder b(c.initial_yaw_deg * kDeg);
    b.stand(c.static_s).speed_to(12 * c.speed_scale, 30).cruise(1800).speed_to(0, 30).stand(60);
    return {b.build(), {}};
  }
  if (c.name == "short") return out_and_back(c, short_outbound, c.speed_scale, 1.0);
  const Outbound outbound = c.name == "long" ? long_outbound : paper_outbound;
  // Paper and long: solve the cruise stretch for 2.1 h in all, then the speed for 55.6 km in all. The
  // distance is linear in speed (the U-turn's walking pace aside), so one rescaling is exact
  // up to the U-turn, and a second pass absorbs it.
  constexpr double kTargetS = 2.1 * 3600.0, kTargetM = 55600.0;
  const ScenarioRoute unit = out_and_back(c, outbound, 1.0, 1.0);
  const ScenarioRoute no_cruise = out_and_back(c, outbound, 1.0, 1e-9);
  const double cruise_s = unit.route.duration() - no_cruise.route.duration();
  const double cruise_factor = 1.0 + (kTargetS - unit.route.duration()) / cruise_s;
  double speed = 1.0;
  for (int pass = 0; pass < 2; ++pass)
    speed *= kTargetM / out_and_back(c, outbound, speed, cruise_factor).route.distance();
  return out_and_back(c, outbound, speed * c.speed_scale, cruise_factor);
}

}  // namespace ldvrig::nav
